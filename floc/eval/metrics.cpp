#include "floc/eval/metrics.h"

#include <algorithm>
#include <cmath>

#include "floc/core/error.h"

namespace floc::eval {

RecallMetrics ComputeRecall(const std::vector<double>& pos, const std::vector<double>& yaw) {
  FLOC_CHECK(pos.size() == yaw.size(), "recall: position and orientation errors differ in count");
  RecallMetrics m;
  m.n = static_cast<int>(pos.size());
  if (m.n == 0) return m;
  int a = 0, b = 0, c = 0, d = 0;
  for (size_t i = 0; i < pos.size(); ++i) {
    a += RecallHit(pos[i], yaw[i], 0.1, false);
    b += RecallHit(pos[i], yaw[i], 0.5, false);
    c += RecallHit(pos[i], yaw[i], 1.0, false);
    d += RecallHit(pos[i], yaw[i], 1.0, true);
  }
  m.recall_0_1m = static_cast<double>(a) / m.n;
  m.recall_0_5m = static_cast<double>(b) / m.n;
  m.recall_1m = static_cast<double>(c) / m.n;
  m.recall_1m_30deg = static_cast<double>(d) / m.n;
  return m;
}

double YawErrorDeg(double predicted, double truth) {
  double e = std::fmod(predicted - truth, 2 * M_PI);
  if (e < 0) e += 2 * M_PI;
  return std::min(e, 2 * M_PI - e) / M_PI * 180.0;
}

TrackingMetrics ComputeTrackingMetrics(const std::vector<PieceErrors>& pieces) {
  TrackingMetrics m;
  m.n = static_cast<int>(pieces.size());
  if (m.n == 0) return m;
  int s10 = 0, s5 = 0, s3 = 0, s2 = 0;
  double sum_all = 0, sum_ok = 0;
  for (const auto& p : pieces) {
    FLOC_CHECK(!p.last_errors_m.empty(), "tracking: a piece has no frames to score");
    const double worst = *std::max_element(p.last_errors_m.begin(), p.last_errors_m.end());
    double sq = 0;
    for (double e : p.last_errors_m) sq += e * e;
    const double rmse = std::sqrt(sq / p.last_errors_m.size());
    sum_all += rmse;
    if (PieceSucceeds(worst, 1.0)) {
      ++s10;
      sum_ok += rmse;
    }
    s5 += PieceSucceeds(worst, 0.5);
    s3 += PieceSucceeds(worst, 0.3);
    s2 += PieceSucceeds(worst, 0.2);
  }
  m.success_1m = static_cast<double>(s10) / m.n;
  m.success_0_5m = static_cast<double>(s5) / m.n;
  m.success_0_3m = static_cast<double>(s3) / m.n;
  m.success_0_2m = static_cast<double>(s2) / m.n;
  m.rmse_a_m = sum_all / m.n;
  if (s10 > 0) m.rmse_s_m = sum_ok / s10;
  return m;
}

}  // namespace floc::eval
