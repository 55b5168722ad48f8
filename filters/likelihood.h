#pragma once
// Ray likelihood volume (the reference's "localize"): for every DESDF cell and orientation o,
// cost = sum_v |desdf(r, c, o + v - V/2) - ray_rev(v)| (orientation circular, rays reversed
// to counter-clockwise order), likelihood = exp(-cost / lambda). Plain float buffers in and
// out: no LibTorch here.
#include <cstdint>
#include <vector>

namespace floc {
class ConfigNode;
}

namespace floc::filters {

struct LikelihoodOptions {
  double lambda = 40.0;  // temperature of exp(-L1 / lambda)
  int threads = 0;       // 0: all cores; set by the caller (a `threads` key is refused)
};
LikelihoodOptions LoadLikelihoodOptions(const ConfigNode& node);

// Cell-grid pose: x along columns, y along rows (cells), yaw in radians.
struct CellPose {
  double x_cell = 0, y_cell = 0, yaw_rad = 0;
  float score = 0;
};

struct LikelihoodVolume {
  int rows = 0, cols = 0, orientations = 0;
  std::vector<float> prob;        // [rows, cols, O]
  std::vector<float> prob_2d;     // [rows, cols], max over orientation
  std::vector<int32_t> argmax_o;  // [rows, cols], orientation of that max (first on ties)
};

// desdf: [rows, cols, O]; rays: V values left to right (clockwise). Reuses `out`'s buffers.
void ComputeLikelihood(const float* desdf, int rows, int cols, int orientations, const float* rays,
                       int num_rays, const LikelihoodOptions& options, LikelihoodVolume* out);
// Plain loops, for tests.
void ComputeLikelihoodPlain(const float* desdf, int rows, int cols, int orientations,
                            const float* rays, int num_rays, double lambda, LikelihoodVolume* out);

// Global maximum of a 2-D map (first in row-major order on ties) with its orientation.
CellPose ArgmaxPose(const float* prob_2d, const int32_t* argmax_o, int rows, int cols,
                    int orientations);
// Max over orientation of a [rows, cols, O] volume, then ArgmaxPose.
CellPose ArgmaxPoseOfVolume(const float* volume, int rows, int cols, int orientations);

}  // namespace floc::filters
