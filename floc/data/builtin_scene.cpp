#include "floc/data/builtin_scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <opencv2/imgproc.hpp>
#include <random>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/data/text_io.h"
#include "floc/geometry/camera.h"

namespace floc::data {
namespace {

using geometry::Floorplan;
using geometry::Pose2;

struct Rect {
  int r0, c0, r1, c1;  // [r0, r1) x [c0, c1) in pixels
};

void FillRect(cv::Mat& m, int r0, int c0, int r1, int c1, uint8_t v) {
  r0 = std::max(r0, 0);
  c0 = std::max(c0, 0);
  r1 = std::min(r1, m.rows);
  c1 = std::min(c1, m.cols);
  if (r1 > r0 && c1 > c0) m(cv::Rect(c0, r0, c1 - c0, r1 - r0)).setTo(v);
}

// Splits rooms larger than max_px along their long side with a wall holding one door.
void Split(cv::Mat& m, Rect room, int wall, int door, int max_px, std::mt19937_64& rng) {
  const int h = room.r1 - room.r0, w = room.c1 - room.c0;
  if (std::max(h, w) <= max_px) return;
  std::uniform_real_distribution<double> frac(0.35, 0.65);
  const bool vertical = w >= h;  // a vertical wall splits the width
  const int len = vertical ? w : h;
  const int at = (vertical ? room.c0 : room.r0) + static_cast<int>(len * frac(rng));
  const int span0 = vertical ? room.r0 : room.c0, span1 = vertical ? room.r1 : room.c1;
  std::uniform_int_distribution<int> door_at(span0 + wall, std::max(span0 + wall, span1 - wall - door));
  const int d0 = door_at(rng);
  if (vertical) {
    FillRect(m, room.r0, at, room.r1, at + wall, 0);
    FillRect(m, d0, at, d0 + door, at + wall, 255);
    Split(m, {room.r0, room.c0, room.r1, at}, wall, door, max_px, rng);
    Split(m, {room.r0, at + wall, room.r1, room.c1}, wall, door, max_px, rng);
  } else {
    FillRect(m, at, room.c0, at + wall, room.c1, 0);
    FillRect(m, at, d0, at + wall, d0 + door, 255);
    Split(m, {room.r0, room.c0, at, room.c1}, wall, door, max_px, rng);
    Split(m, {at + wall, room.c0, room.r1, room.c1}, wall, door, max_px, rng);
  }
}

Pose2 PixelPose(const Floorplan& fp, double row, double col, double yaw) {
  return {fp.ColToWorld(col), fp.RowToWorld(row), geometry::WrapAngle(yaw)};
}

double ClearanceAt(const Floorplan& fp, const std::vector<float>& clear, double x_m, double y_m) {
  const int c = static_cast<int>(std::floor(fp.WorldToCol(x_m)));
  const int r = static_cast<int>(std::floor(fp.WorldToRow(y_m)));
  if (!fp.InBounds(r, c)) return 0.0;
  return clear[static_cast<size_t>(r) * fp.cols() + c];
}

std::vector<Pose2> ChunkPoses(const Floorplan& fp, const std::vector<float>& clear, int chunks,
                              std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ur(0, fp.rows()), uc(0, fp.cols()), uyaw(-M_PI, M_PI);
  std::uniform_real_distribution<double> step(0.15, 0.35), turn(-0.2, 0.2);
  std::vector<Pose2> poses;
  int attempts = 0;
  while (static_cast<int>(poses.size()) < chunks * 4) {
    if (++attempts > chunks * 10000) throw Error("builtin scene: cannot place camera chunks in free space");
    Pose2 p = PixelPose(fp, ur(rng), uc(rng), uyaw(rng));
    if (ClearanceAt(fp, clear, p.x_m, p.y_m) < 0.3) continue;
    std::vector<Pose2> chunk{p};
    bool ok = true;
    for (int v = 1; v < 4 && ok; ++v) {
      const double s = step(rng);
      Pose2 n{p.x_m + s * std::cos(p.yaw_rad), p.y_m + s * std::sin(p.yaw_rad),
              geometry::WrapAngle(p.yaw_rad + turn(rng))};
      ok = ClearanceAt(fp, clear, n.x_m, n.y_m) >= 0.2;
      chunk.push_back(n);
      p = n;
    }
    if (ok) poses.insert(poses.end(), chunk.begin(), chunk.end());
  }
  return poses;
}

// Smooth trajectory: BFS paths between random goals on a 0.1 m grid of cells with clearance,
// followed at 0.15 m per frame, turning at most 0.25 rad per frame (in place when needed).
std::vector<Pose2> TrajectoryPoses(const Floorplan& fp, const std::vector<float>& clear,
                                   int frames, std::mt19937_64& rng) {
  const double cell_m = 0.1;
  const int gr = static_cast<int>(fp.rows() * fp.resolution_m_per_px() / cell_m);
  const int gc = static_cast<int>(fp.cols() * fp.resolution_m_per_px() / cell_m);
  auto centre = [&](int i) {
    return std::pair<double, double>{(i % gc + 0.5) * cell_m - fp.cols() * fp.resolution_m_per_px() / 2,
                                     (i / gc + 0.5) * cell_m - fp.rows() * fp.resolution_m_per_px() / 2};
  };
  std::vector<uint8_t> ok(static_cast<size_t>(gr) * gc);
  std::vector<int> cells;
  for (int i = 0; i < gr * gc; ++i) {
    auto [x, y] = centre(i);
    ok[i] = ClearanceAt(fp, clear, x, y) >= 0.3;
    if (ok[i]) cells.push_back(i);
  }
  if (cells.empty()) throw Error("builtin scene: no room for a trajectory");
  std::uniform_int_distribution<size_t> pick(0, cells.size() - 1);
  int cur = cells[pick(rng)];
  auto [x0, y0] = centre(cur);
  Pose2 pose{x0, y0, 0.0};
  std::vector<Pose2> out;
  int stuck = 0;
  while (static_cast<int>(out.size()) < frames) {
    const int goal = cells[pick(rng)];
    std::vector<int> prev(ok.size(), -1);
    std::deque<int> q{cur};
    prev[cur] = cur;
    while (!q.empty() && prev[goal] < 0) {
      const int i = q.front();
      q.pop_front();
      const int r = i / gc, c = i % gc;
      const int nb[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
      for (auto& d : nb) {
        const int rr = r + d[0], cc = c + d[1];
        if (rr < 0 || cc < 0 || rr >= gr || cc >= gc) continue;
        const int j = rr * gc + cc;
        if (!ok[j] || prev[j] >= 0) continue;
        prev[j] = i;
        q.push_back(j);
      }
    }
    if (prev[goal] < 0) {
      if (++stuck > 1000) throw Error("builtin scene: trajectory planner found no reachable goal");
      continue;
    }
    std::vector<int> path;
    for (int i = goal; i != cur; i = prev[i]) path.push_back(i);
    std::reverse(path.begin(), path.end());
    // Waypoints every 3 cells keep the motion smooth.
    for (size_t k = 2; k < path.size() && static_cast<int>(out.size()) < frames; k += 3) {
      auto [tx, ty] = centre(path[k]);
      while (static_cast<int>(out.size()) < frames) {
        const double dx = tx - pose.x_m, dy = ty - pose.y_m, dist = std::hypot(dx, dy);
        if (dist < 0.08) break;
        const double want = std::atan2(dy, dx);
        const double dyaw = geometry::WrapAngle(want - pose.yaw_rad);
        const double turn = std::clamp(dyaw, -0.25, 0.25);
        pose.yaw_rad = geometry::WrapAngle(pose.yaw_rad + turn);
        if (std::fabs(dyaw) < 0.5) {
          const double s = std::min(0.15, dist);
          pose.x_m += s * std::cos(pose.yaw_rad);
          pose.y_m += s * std::sin(pose.yaw_rad);
        }
        out.push_back(pose);
      }
    }
    cur = goal;
  }
  return out;
}

void WriteScene(const std::string& dir, const Floorplan& fp, const std::vector<Pose2>& poses, double f_w) {
  MakeDirs(dir);
  fp.SavePng(dir + "/map.png");
  SavePoses(dir + "/poses.txt", poses);
  for (int n : {40, 160}) {
    std::vector<std::vector<float>> depths;
    depths.reserve(poses.size());
    for (const auto& p : poses) depths.push_back(geometry::ColumnDepths(fp, p, n, f_w, 15.0));
    SaveDepths(fmt::format("{}/depth{}.txt", dir, n), depths);
  }
}

void WriteSetFiles(const std::string& set_dir, const std::vector<std::string>& scenes, double f_w) {
  std::string split = "train: []\nval: []\ntest:\n";
  for (const auto& s : scenes) split += "  - " + s + "\n";
  WriteFileAtomic(set_dir + "/split.yaml", split);
  WriteFileAtomic(set_dir + "/camera.yaml",
                  fmt::format("F_W: {}\nwidth: 640\nheight: 480\ncamera_height_m: 1.5\n", f_w));
}

}  // namespace

Floorplan MakeBuiltinFloorplan(uint64_t seed, double width_m, double height_m, double res) {
  const int margin = static_cast<int>(0.3 / res), wall = std::max(1, static_cast<int>(std::lround(0.1 / res)));
  const int rows = static_cast<int>(height_m / res) + 2 * margin;
  const int cols = static_cast<int>(width_m / res) + 2 * margin;
  cv::Mat m(rows, cols, CV_8UC1, cv::Scalar(255));
  // Outer walls.
  FillRect(m, margin, margin, rows - margin, margin + wall, 0);
  FillRect(m, margin, cols - margin - wall, rows - margin, cols - margin, 0);
  FillRect(m, margin, margin, margin + wall, cols - margin, 0);
  FillRect(m, rows - margin - wall, margin, rows - margin, cols - margin, 0);
  std::mt19937_64 rng(seed);
  const Rect inner{margin + wall, margin + wall, rows - margin - wall, cols - margin - wall};
  Split(m, inner, wall, static_cast<int>(0.9 / res), static_cast<int>(4.5 / res), rng);
  // A few pillars break the symmetry of identical rooms.
  std::uniform_int_distribution<int> pr(inner.r0 + 50, inner.r1 - 80), pc(inner.c0 + 50, inner.c1 - 80);
  const int pillar = static_cast<int>(0.3 / res);
  for (int i = 0; i < 3; ++i) {
    const int r = pr(rng), c = pc(rng);
    FillRect(m, r, c, r + pillar, c + pillar, 0);
  }
  std::vector<uint8_t> values(m.data, m.data + m.total());
  return Floorplan(rows, cols, std::move(values), res);
}

std::vector<float> ClearanceMap(const Floorplan& fp) {
  cv::Mat free(fp.rows(), fp.cols(), CV_8UC1, const_cast<uint8_t*>(fp.values().data()));
  cv::Mat mask = free == 255, dist;
  cv::distanceTransform(mask, dist, cv::DIST_L2, 5, CV_32F);
  std::vector<float> out(dist.begin<float>(), dist.end<float>());
  for (auto& v : out) v *= static_cast<float>(fp.resolution_m_per_px());
  return out;
}

std::vector<std::string> WriteBuiltinSets(const std::string& root, const BuiltinSetOptions& o) {
  const std::string set_f = root + "/builtin_f", set_t = root + "/builtin_t";
  std::vector<std::string> scenes;
  for (int s = 0; s < o.num_scenes; ++s) {
    const std::string name = fmt::format("scene_{:03d}", s);
    scenes.push_back(name);
    std::mt19937_64 rng(o.seed * 1000003ULL + s);
    const Floorplan fp = MakeBuiltinFloorplan(o.seed * 7919ULL + s, o.width_m, o.height_m, o.resolution_m_per_px);
    const auto clear = ClearanceMap(fp);
    WriteScene(set_f + "/" + name, fp, ChunkPoses(fp, clear, o.chunks_per_scene, rng), o.f_w);
    WriteScene(set_t + "/" + name, fp, TrajectoryPoses(fp, clear, o.trajectory_frames, rng), o.f_w);
  }
  WriteSetFiles(set_f, scenes, o.f_w);
  WriteSetFiles(set_t, scenes, o.f_w);
  return {set_f, set_t};
}

}  // namespace floc::data
