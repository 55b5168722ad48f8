#include "floc/synth/navigation.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <queue>

#include "floc/core/error.h"

namespace floc::synth {

using geometry::Pose2;

std::vector<float> ClearanceMap(const geometry::Floorplan& fp) {
  cv::Mat free(fp.rows(), fp.cols(), CV_8UC1, const_cast<uint8_t*>(fp.values().data()));
  cv::Mat dist;
  cv::distanceTransform(free == 255, dist, cv::DIST_L2, 5, CV_32F);
  std::vector<float> out(dist.begin<float>(), dist.end<float>());
  for (auto& v : out) v *= static_cast<float>(fp.resolution_m_per_px());
  return out;
}

NavGrid::NavGrid(const geometry::Floorplan& fp, const std::vector<float>& clear, double cell_m,
                 double radius_m)
    : cell_m_(cell_m) {
  const double w = fp.cols() * fp.resolution_m_per_px(), h = fp.rows() * fp.resolution_m_per_px();
  rows_ = static_cast<int>(h / cell_m);
  cols_ = static_cast<int>(w / cell_m);
  x0_ = -w / 2;
  y0_ = -h / 2;
  ok_.assign(static_cast<size_t>(rows_) * cols_, 0);
  for (int i = 0; i < rows_ * cols_; ++i) {
    const auto [x, y] = Centre(i);
    const int r = static_cast<int>(std::floor(fp.WorldToRow(y))),
              c = static_cast<int>(std::floor(fp.WorldToCol(x)));
    if (fp.InBounds(r, c) && clear[static_cast<size_t>(r) * fp.cols() + c] >= radius_m) {
      ok_[i] = 1;
      free_.push_back(i);
    }
  }
}

int NavGrid::CellAt(double x, double y) const {
  const int c = static_cast<int>(std::floor((x - x0_) / cell_m_)),
            r = static_cast<int>(std::floor((y - y0_) / cell_m_));
  if (r < 0 || c < 0 || r >= rows_ || c >= cols_) return -1;
  const int i = r * cols_ + c;
  return ok_[i] ? i : -1;
}

std::pair<double, double> NavGrid::Centre(int i) const {
  return {x0_ + (i % cols_ + 0.5) * cell_m_, y0_ + (i / cols_ + 0.5) * cell_m_};
}

std::vector<float> NavGrid::Distances(int start) const {
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> d(ok_.size(), inf);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  d[start] = 0;
  q.push({0.f, start});
  const int dr[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dc[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const float step[8] = {1, 1, 1, 1, 1.41421356f, 1.41421356f, 1.41421356f, 1.41421356f};
  while (!q.empty()) {
    const auto [dist, i] = q.top();
    q.pop();
    if (dist > d[i]) continue;
    const int r = i / cols_, c = i % cols_;
    for (int k = 0; k < 8; ++k) {
      const int rr = r + dr[k], cc = c + dc[k];
      if (rr < 0 || cc < 0 || rr >= rows_ || cc >= cols_) continue;
      const int j = rr * cols_ + cc;
      if (!ok_[j]) continue;
      // Diagonal moves may not cut a blocked corner.
      if (k >= 4 && (!ok_[r * cols_ + cc] || !ok_[rr * cols_ + c])) continue;
      const float nd = dist + step[k] * static_cast<float>(cell_m_);
      if (nd < d[j]) {
        d[j] = nd;
        q.push({nd, j});
      }
    }
  }
  return d;
}

std::vector<int> NavGrid::Path(int start, int goal) const {
  const std::vector<float> d = Distances(goal);
  if (!std::isfinite(d[start])) return {};
  // Walk downhill from the start towards the goal.
  std::vector<int> path{start};
  int cur = start;
  const int dr[8] = {1, -1, 0, 0, 1, 1, -1, -1}, dc[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  while (cur != goal) {
    const int r = cur / cols_, c = cur % cols_;
    int best = -1;
    for (int k = 0; k < 8; ++k) {
      const int rr = r + dr[k], cc = c + dc[k];
      if (rr < 0 || cc < 0 || rr >= rows_ || cc >= cols_) continue;
      const int j = rr * cols_ + cc;
      if (!ok_[j] || (k >= 4 && (!ok_[r * cols_ + cc] || !ok_[rr * cols_ + c]))) continue;
      if (best < 0 || d[j] < d[best]) best = j;
    }
    if (best < 0 || d[best] >= d[cur]) break;
    cur = best;
    path.push_back(cur);
  }
  return path;
}

namespace {

double ClearanceAt(const geometry::Floorplan& fp, const std::vector<float>& clear, double x,
                   double y) {
  const int c = static_cast<int>(std::floor(fp.WorldToCol(x))),
            r = static_cast<int>(std::floor(fp.WorldToRow(y)));
  if (!fp.InBounds(r, c)) return 0.0;
  return clear[static_cast<size_t>(r) * fp.cols() + c];
}

}  // namespace

std::vector<Pose2> SampleChunks(const geometry::Floorplan& fp, const std::vector<float>& clear,
                                int chunks, const ChunkOptions& o, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ur(0, fp.rows()), uc(0, fp.cols()), uyaw(-M_PI, M_PI),
      u01(0, 1);
  std::uniform_real_distribution<double> step(o.step_min_m, o.step_max_m), turn(-0.2, 0.2),
      spin(0.25, 0.7);
  std::vector<Pose2> poses;
  int64_t attempts = 0;
  while (static_cast<int>(poses.size()) < chunks * o.views) {
    if (++attempts > static_cast<int64_t>(chunks) * 20000) {
      throw Error(fmt::format("chunk sampler: cannot place {}-view chunks with {} m clearance",
                              o.views, o.min_clearance_m));
    }
    Pose2 p{fp.ColToWorld(uc(rng)), fp.RowToWorld(ur(rng)), uyaw(rng)};
    if (ClearanceAt(fp, clear, p.x_m, p.y_m) < o.min_clearance_m) continue;
    std::vector<Pose2> chunk{p};
    bool ok = true;
    for (int v = 1; v < o.views && ok; ++v) {
      Pose2 n = p;
      if (o.general_motion && u01(rng) < 0.5) {
        // Turn in place (general motion, as gibson_g).
        n.yaw_rad = geometry::WrapAngle(p.yaw_rad + (u01(rng) < 0.5 ? -1 : 1) * spin(rng));
      } else {
        const double s = step(rng);
        n = {p.x_m + s * std::cos(p.yaw_rad), p.y_m + s * std::sin(p.yaw_rad),
             geometry::WrapAngle(p.yaw_rad + turn(rng))};
      }
      ok = ClearanceAt(fp, clear, n.x_m, n.y_m) >= o.min_clearance_m;
      chunk.push_back(n);
      p = n;
    }
    if (ok) poses.insert(poses.end(), chunk.begin(), chunk.end());
  }
  return poses;
}

std::vector<Pose2> SampleTrajectory(const geometry::Floorplan& fp, const std::vector<float>& clear,
                                    int frames, const TrajectoryOptions& o, std::mt19937_64& rng) {
  const NavGrid grid(fp, clear, 0.1, o.min_clearance_m);
  if (grid.free_cells().empty())
    throw Error("trajectory sampler: no free space with the required clearance");
  std::uniform_int_distribution<size_t> pick(0, grid.free_cells().size() - 1);
  int cur = grid.free_cells()[pick(rng)];
  const auto [x0, y0] = grid.Centre(cur);
  Pose2 pose{x0, y0, 0.0};
  std::vector<Pose2> out;
  int failures = 0;
  while (static_cast<int>(out.size()) < frames) {
    const int goal = grid.free_cells()[pick(rng)];
    const std::vector<int> path = grid.Path(cur, goal);
    if (path.size() < 10) {
      if (++failures > 1000) throw Error("trajectory sampler: no reachable goal from the start");
      continue;
    }
    for (size_t k = 3; k < path.size() && static_cast<int>(out.size()) < frames; k += 3) {
      const auto [tx, ty] = grid.Centre(path[k]);
      while (static_cast<int>(out.size()) < frames) {
        const double dx = tx - pose.x_m, dy = ty - pose.y_m, dist = std::hypot(dx, dy);
        if (dist < 0.08) break;
        const double dyaw = geometry::WrapAngle(std::atan2(dy, dx) - pose.yaw_rad);
        pose.yaw_rad =
            geometry::WrapAngle(pose.yaw_rad + std::clamp(dyaw, -o.max_turn_rad, o.max_turn_rad));
        if (std::fabs(dyaw) < 2 * o.max_turn_rad) {
          const double s = std::min(o.step_m, dist);
          pose.x_m += s * std::cos(pose.yaw_rad);
          pose.y_m += s * std::sin(pose.yaw_rad);
        }
        out.push_back(pose);
      }
    }
    cur = path.back();
  }
  return out;
}

}  // namespace floc::synth
