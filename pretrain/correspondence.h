#pragma once
// Pixel correspondences between two posed views from their per-pixel depth (the
// view-invariance term of the 3DP-as-described / Pri3D-style pre-training): unproject a pixel
// with its depth, move it into the other camera, project it, and keep it where the other view's
// depth agrees (no occlusion). Torch-free. Written by hand: the renderer's camera convention
// (floc/synth/renderer.h) is this codebase's own, and no stack library reprojects with it.
//
// Camera (as the renderer): pose (x, y, yaw) on the floor plane, forward along yaw, square
// pixels, principal point at the image centre ((W - 1) / 2, (H - 1) / 2), focal length
// f = F_W * W pixels; a pixel (u, v) at depth d (along the optical axis) is the camera-frame
// point forward d, left d (cx - u) / f, up d (cy - v) / f. Every view is at the same height.
#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "floc/geometry/pose.h"

namespace floc::pretrain {

struct ViewCamera {
  int width = 128, height = 128;  // full-resolution pixels (the depth images' size)
  double f_w = 0.5;
  // grid_sample's coordinates (align_corners false) of a pixel column u and row v, at any
  // resolution of the same view.
  float GridU(double u) const { return static_cast<float>((u + 0.5) / width * 2.0 - 1.0); }
  float GridV(double v) const { return static_cast<float>((v + 0.5) / height * 2.0 - 1.0); }
};

// A point in a view's camera frame (metres): forward, left, up.
struct CameraPoint {
  double fwd = 0, left = 0, up = 0;
};
CameraPoint Unproject(const ViewCamera& cam, double u, double v, double depth_m);
// The camera-frame point of view `a` in the frame of view `b` (both at the same height).
CameraPoint MoveToView(const CameraPoint& p, const geometry::Pose2& a, const geometry::Pose2& b);
// Pixel coordinates of a camera-frame point; false when it is not in front (forward <= 1 cm).
bool Project(const ViewCamera& cam, const CameraPoint& p, double* u, double* v);

// A box of voxels in a view's camera frame (the SPA-style pre-training's volume): forward and
// left in [-half_extent_m, half_extent_m], up in [up_min_m, up_max_m], nx x ny x nz cells;
// voxel (x, y, z) (x forward, y left, z up) has index (z * ny + y) * nx + x, the order of a
// [nz, ny, nx] tensor (Conv3d's D, H, W).
struct VoxelBox {
  int nx = 32, ny = 32, nz = 8;
  double half_extent_m = 4.0, up_min_m = -1.6, up_max_m = 1.3;
  int64_t Count() const { return static_cast<int64_t>(nx) * ny * nz; }
  CameraPoint Centre(int64_t index) const;
  bool Contains(const CameraPoint& p) const;
  // grid_sample's coordinates of a point (align_corners false: -1 and 1 are the box's faces,
  // voxel centres at (i + 0.5) / n * 2 - 1), in its order (x: forward, y: left, z: up):
  // scale * (forward, left, up) + shift, per axis.
  std::array<float, 3> Normalized(const CameraPoint& p) const;
  std::array<double, 3> Scale() const;
  std::array<double, 3> Shift() const;
};

// A view's depth on a regular sample grid: sample (r, c) is the full-resolution pixel
// (c * step + offset, r * step + offset); 0: no depth.
struct DepthGrid {
  int rows = 0, cols = 0, step = 1, offset = 0;
  std::vector<float> depth_m;    // rows * cols
  std::vector<uint8_t> classes;  // rows * cols surface class ids, or empty (not loaded)
  double U(int c) const { return c * step + offset; }
  double V(int r) const { return r * step + offset; }
  float At(int r, int c) const { return depth_m[static_cast<size_t>(r) * cols + c]; }
};
// The indices of a grid's samples that have a depth, in a random order; `none` is the error
// message when there is none.
std::vector<int> ShuffledSamplesWithDepth(const DepthGrid& g, std::mt19937_64& rng,
                                          const char* none);

// Samples every `step` pixels (from pixel step / 2) of a depth image in millimetres.
DepthGrid SampleDepth(const std::vector<uint16_t>& depth_mm, int height, int width, int step);

// The capture camera (<episodes_dir>/camera.yaml); an error naming `method` when there is none.
ViewCamera LoadCaptureCamera(const std::string& episodes_dir, const std::string& method);

// The depth grids of captures (<episodes_dir>/depth/<image>, 16-bit mm, `cam`'s size) sampled
// every `step` pixels, and with `classes` their class ids (<episodes_dir>/classes/<image>) at
// the same samples. An error names the file and `method` (what needs them) and how to make them
// (floc synth targets).
std::vector<DepthGrid> LoadCaptureGrids(const std::string& episodes_dir,
                                        const std::vector<std::string>& images,
                                        const ViewCamera& cam, int step, bool classes, int threads,
                                        const std::string& method);

struct Match {
  int sample = 0;       // sample index (r * cols + c) in view a's grid
  double u = 0, v = 0;  // where it appears in view b (full-resolution pixels)
};
struct MatchOptions {
  double tol_abs_m = 0.05, tol_rel = 0.05;  // agreement: |d_b - d| <= max(abs, rel * d)
  int every = 1;                            // test every k-th sample of a (1: all)
};
// The samples of a seen by b: in front of b, inside its image, and within the depth agreement
// of b's nearest sample (an occluded or out-of-view point has none).
std::vector<Match> Correspondences(const ViewCamera& cam, const geometry::Pose2& pose_a,
                                   const DepthGrid& a, const geometry::Pose2& pose_b,
                                   const DepthGrid& b, const MatchOptions& o);

}  // namespace floc::pretrain
