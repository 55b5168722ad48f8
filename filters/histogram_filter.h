#pragma once
// Histogram filter over the (rows, cols, O) DESDF volume (F3Loc's sequential localization):
// uniform prior, Bayes update with a ray likelihood, and the reference's motion update
// ("transit"): per-orientation Gaussian translation kernels, a circular rotation kernel, then
// normalization to sum 1.
#include <vector>

#include "filters/likelihood.h"
#include "floc/geometry/pose.h"

namespace floc {
class ConfigNode;
}

namespace floc::filters {

struct MotionModelOptions {
  double sigma_yaw_rad = 0.1;  // sig_o
  double sigma_x_m = 0.05;     // sig_x
  double sigma_y_m = 0.05;     // sig_y
  int trans_kernel_size = 5;   // tsize (odd), cells
  int rot_kernel_size = 5;     // rsize (odd), orientation bins
  double cell_size_m = 0.1;    // resolution of the grid: the DESDF's, set by the caller
  int threads = 0;             // 0: all cores; set by the caller
};
// The values F3Loc's gibson_t evaluation uses: 0.1 / 0.1 / 0.1, 7 x 7, 7.
MotionModelOptions TrackingMotionOptions();
// The sigmas and kernel sizes; `cell_size_m` and `threads` keys are refused (the DESDF grid and
// the caller decide them).
MotionModelOptions LoadMotionModelOptions(const ConfigNode& node, MotionModelOptions defaults);

// One motion update of `in` by the ego-motion (dx, dy in metres in the robot frame, dyaw).
// Fast path: the 2-D Gaussian is separable, so each orientation's t x t kernel is applied as a
// row pass and a column pass, vectorized over the contiguous orientation axis.
void MotionUpdate(const float* in, int rows, int cols, int orientations,
                  const geometry::Pose2& motion, const MotionModelOptions& options, float* out);
// Plain loops with the full 2-D kernels, for tests.
void MotionUpdatePlain(const float* in, int rows, int cols, int orientations,
                       const geometry::Pose2& motion, const MotionModelOptions& options,
                       float* out);

class HistogramFilter {
 public:
  HistogramFilter(int rows, int cols, int orientations, MotionModelOptions options);
  void ResetUniform();
  // belief <- belief * likelihood, renormalized. Throws when the product has no mass left
  // (NaN in the likelihood, or all zero) instead of continuing from garbage.
  void Update(const float* likelihood);
  // belief <- MotionUpdate(belief, motion).
  void Predict(const geometry::Pose2& motion);
  CellPose Estimate() const;
  const std::vector<float>& belief() const { return belief_; }
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  int orientations() const { return orientations_; }

 private:
  int rows_, cols_, orientations_;
  MotionModelOptions options_;
  std::vector<float> belief_, scratch_;
};

}  // namespace floc::filters
