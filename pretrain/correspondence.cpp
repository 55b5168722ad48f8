#include "pretrain/correspondence.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/parallel.h"
#include "floc/core/png16.h"
#include "floc/data/dataset.h"

namespace floc::pretrain {

CameraPoint Unproject(const ViewCamera& cam, double u, double v, double depth_m) {
  const double f = cam.f_w * cam.width, cx = (cam.width - 1) / 2.0, cy = (cam.height - 1) / 2.0;
  return {depth_m, depth_m * (cx - u) / f, depth_m * (cy - v) / f};
}

CameraPoint MoveToView(const CameraPoint& p, const geometry::Pose2& a, const geometry::Pose2& b) {
  const double ca = std::cos(a.yaw_rad), sa = std::sin(a.yaw_rad);
  const double x = a.x_m + p.fwd * ca - p.left * sa, y = a.y_m + p.fwd * sa + p.left * ca;
  const double dx = x - b.x_m, dy = y - b.y_m;
  const double cb = std::cos(b.yaw_rad), sb = std::sin(b.yaw_rad);
  return {dx * cb + dy * sb, -dx * sb + dy * cb, p.up};
}

bool Project(const ViewCamera& cam, const CameraPoint& p, double* u, double* v) {
  if (!(p.fwd > 0.01)) return false;
  const double f = cam.f_w * cam.width, cx = (cam.width - 1) / 2.0, cy = (cam.height - 1) / 2.0;
  *u = cx - f * p.left / p.fwd;
  *v = cy - f * p.up / p.fwd;
  return true;
}

CameraPoint VoxelBox::Centre(int64_t index) const {
  const int64_t x = index % nx, y = index / nx % ny, z = index / (static_cast<int64_t>(nx) * ny);
  const double e = 2 * half_extent_m;
  return {-half_extent_m + (x + 0.5) * e / nx, -half_extent_m + (y + 0.5) * e / ny,
          up_min_m + (z + 0.5) * (up_max_m - up_min_m) / nz};
}

bool VoxelBox::Contains(const CameraPoint& p) const {
  return std::abs(p.fwd) < half_extent_m && std::abs(p.left) < half_extent_m && p.up > up_min_m &&
         p.up < up_max_m;
}

std::array<double, 3> VoxelBox::Scale() const {
  return {1.0 / half_extent_m, 1.0 / half_extent_m, 2.0 / (up_max_m - up_min_m)};
}

std::array<double, 3> VoxelBox::Shift() const {
  return {0.0, 0.0, -2.0 * up_min_m / (up_max_m - up_min_m) - 1.0};
}

std::array<float, 3> VoxelBox::Normalized(const CameraPoint& p) const {
  const std::array<double, 3> a = Scale(), b = Shift();
  return {static_cast<float>(p.fwd * a[0] + b[0]), static_cast<float>(p.left * a[1] + b[1]),
          static_cast<float>(p.up * a[2] + b[2])};
}

DepthGrid SampleDepth(const std::vector<uint16_t>& depth_mm, int height, int width, int step) {
  FLOC_CHECK(step >= 1 && static_cast<size_t>(height) * width == depth_mm.size(),
             "SampleDepth: image size");
  DepthGrid g;
  g.step = step;
  g.offset = step / 2;
  g.rows = (height - g.offset + step - 1) / step;
  g.cols = (width - g.offset + step - 1) / step;
  g.depth_m.resize(static_cast<size_t>(g.rows) * g.cols);
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c < g.cols; ++c) {
      const size_t px = static_cast<size_t>(r * step + g.offset) * width + c * step + g.offset;
      g.depth_m[static_cast<size_t>(r) * g.cols + c] = depth_mm[px] / 1000.0f;
    }
  return g;
}

std::vector<int> ShuffledSamplesWithDepth(const DepthGrid& g, std::mt19937_64& rng,
                                          const char* none) {
  std::vector<int> have;
  for (int s = 0; s < g.rows * g.cols; ++s)
    if (g.depth_m[static_cast<size_t>(s)] > 0) have.push_back(s);
  if (have.empty()) throw Error(none);
  std::shuffle(have.begin(), have.end(), rng);
  return have;
}

ViewCamera LoadCaptureCamera(const std::string& episodes_dir, const std::string& method) {
  const data::CameraInfo info = data::LoadCameraInfo(episodes_dir);
  if (!info.from_file) {
    throw Error(fmt::format("{}/camera.yaml does not exist: {} needs the capture camera",
                            episodes_dir, method));
  }
  return {info.width, info.height, info.f_w};
}

std::vector<DepthGrid> LoadCaptureGrids(const std::string& episodes_dir,
                                        const std::vector<std::string>& images,
                                        const ViewCamera& cam, int step, bool classes, int threads,
                                        const std::string& method) {
  std::vector<DepthGrid> grids(images.size());
  auto need = [&](const std::string& path, const char* what) {
    if (!FileExists(path)) {
      throw Error(fmt::format(
          "{} does not exist: {} needs the captures' per-pixel {} (floc synth targets --data "
          "<the dataset>)",
          path, method, what));
    }
  };
  ParallelFor(
      static_cast<int64_t>(images.size()), threads,
      [&](int64_t i) {
        const std::string& image = images[static_cast<size_t>(i)];
        const std::string path = episodes_dir + "/depth/" + image;
        need(path, "depth");
        int rows = 0, cols = 0;
        const std::vector<uint16_t> mm = ReadPng16(path, &rows, &cols);
        if (rows != cam.height || cols != cam.width) {
          throw Error(fmt::format("{}: {} x {} pixels, the capture camera is {} x {}", path, cols,
                                  rows, cam.width, cam.height));
        }
        DepthGrid g = SampleDepth(mm, rows, cols, step);
        if (classes) {
          const std::string cpath = episodes_dir + "/classes/" + image;
          need(cpath, "classes");
          const Image8 c = ReadPng(cpath);
          if (c.rows != rows || c.cols != cols || c.channels != 1)
            throw Error(
                fmt::format("{}: not a {} x {} one-channel class image", cpath, cols, rows));
          g.classes.resize(g.depth_m.size());
          for (int r = 0; r < g.rows; ++r)
            for (int q = 0; q < g.cols; ++q)
              g.classes[static_cast<size_t>(r) * g.cols + q] =
                  c.data[static_cast<size_t>(g.V(r)) * cols + static_cast<size_t>(g.U(q))];
        }
        grids[static_cast<size_t>(i)] = std::move(g);
      },
      16);
  return grids;
}

std::vector<Match> Correspondences(const ViewCamera& cam, const geometry::Pose2& pose_a,
                                   const DepthGrid& a, const geometry::Pose2& pose_b,
                                   const DepthGrid& b, const MatchOptions& o) {
  std::vector<Match> out;
  const int n = a.rows * a.cols;
  for (int s = 0; s < n; s += std::max(1, o.every)) {
    const int r = s / a.cols, c = s % a.cols;
    const double d = a.At(r, c);
    if (!(d > 0)) continue;
    const CameraPoint p = MoveToView(Unproject(cam, a.U(c), a.V(r), d), pose_a, pose_b);
    double u = 0, v = 0;
    if (!Project(cam, p, &u, &v)) continue;
    if (u < -0.5 || v < -0.5 || u > cam.width - 0.5 || v > cam.height - 0.5) continue;
    // b's nearest sample.
    const int cb =
        std::clamp(static_cast<int>(std::lround((u - b.offset) / b.step)), 0, b.cols - 1);
    const int rb =
        std::clamp(static_cast<int>(std::lround((v - b.offset) / b.step)), 0, b.rows - 1);
    const double db = b.At(rb, cb);
    if (!(db > 0) || std::fabs(db - p.fwd) > std::max(o.tol_abs_m, o.tol_rel * p.fwd)) continue;
    out.push_back({s, u, v});
  }
  return out;
}

}  // namespace floc::pretrain
