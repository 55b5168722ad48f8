#pragma once
// Localization metrics exactly as F3Loc reports them.
#include <optional>
#include <vector>

namespace floc::eval {

// Single-frame recall: fraction of frames with position error < tau (strict), and with
// position error < 1 m and orientation error < 30 deg.
struct RecallMetrics {
  int n = 0;
  double recall_0_1m = 0, recall_0_5m = 0, recall_1m = 0, recall_1m_30deg = 0;
};
RecallMetrics ComputeRecall(const std::vector<double>& position_error_m,
                            const std::vector<double>& yaw_error_deg);
// One frame of that recall: position error < tau_m and, with_yaw, orientation error < 30 deg.
inline bool RecallHit(double error_m, double yaw_error_deg, double tau_m, bool with_yaw) {
  return error_m < tau_m && (!with_yaw || yaw_error_deg < 30.0);
}

// Absolute orientation difference wrapped to [0, 180] degrees.
double YawErrorDeg(double predicted_rad, double truth_rad);

// Tracking over trajectory pieces: success at tau when all of the last `window` estimates are
// within tau; RMSE over those frames; RMSE(S) averages the pieces successful at 1 m (empty
// when none is), RMSE(A) all pieces.
struct TrackingMetrics {
  int n = 0;
  double success_1m = 0, success_0_5m = 0, success_0_3m = 0, success_0_2m = 0;
  std::optional<double> rmse_s_m;
  double rmse_a_m = 0;
};
struct PieceErrors {
  std::vector<double> last_errors_m;  // position errors of the last `window` frames
};
TrackingMetrics ComputeTrackingMetrics(const std::vector<PieceErrors>& pieces);
// One piece of that success: its largest error over the scored frames is below tau_m.
inline bool PieceSucceeds(double worst_error_m, double tau_m) { return worst_error_m < tau_m; }

}  // namespace floc::eval
