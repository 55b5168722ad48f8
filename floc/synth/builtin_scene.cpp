#include "floc/synth/builtin_scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/data/text_io.h"
#include "floc/geometry/camera.h"
#include "floc/synth/navigation.h"

namespace floc::synth {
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
  std::uniform_int_distribution<int> door_at(span0 + wall,
                                             std::max(span0 + wall, span1 - wall - door));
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

void WriteScene(const std::string& dir, const Floorplan& fp, const std::vector<Pose2>& exact_poses,
                double f_w) {
  MakeDirs(dir);
  std::vector<Pose2> poses;
  for (const Pose2& p : exact_poses) poses.push_back(data::QuantizePose(p));
  fp.SavePng(dir + "/map.png");
  data::SavePoses(dir + "/poses.txt", poses);
  for (int n : {40, 160}) {
    std::vector<std::vector<float>> depths;
    depths.reserve(poses.size());
    for (const auto& p : poses) depths.push_back(geometry::ColumnDepths(fp, p, n, f_w, 15.0));
    data::SaveDepths(fmt::format("{}/depth{}.txt", dir, n), depths);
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
  const int margin = static_cast<int>(0.3 / res),
            wall = std::max(1, static_cast<int>(std::lround(0.1 / res)));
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
  std::uniform_int_distribution<int> pr(inner.r0 + 50, inner.r1 - 80),
      pc(inner.c0 + 50, inner.c1 - 80);
  const int pillar = static_cast<int>(0.3 / res);
  for (int i = 0; i < 3; ++i) {
    const int r = pr(rng), c = pc(rng);
    FillRect(m, r, c, r + pillar, c + pillar, 0);
  }
  std::vector<uint8_t> values(m.data, m.data + m.total());
  return Floorplan(rows, cols, std::move(values), res);
}

std::vector<std::string> WriteBuiltinSets(const std::string& root, const BuiltinSetOptions& o) {
  const std::string set_f = root + "/builtin_f", set_t = root + "/builtin_t";
  std::vector<std::string> scenes;
  for (int s = 0; s < o.num_scenes; ++s) {
    const std::string name = fmt::format("scene_{:03d}", s);
    scenes.push_back(name);
    std::mt19937_64 rng(o.seed * 1000003ULL + s);
    const Floorplan fp =
        MakeBuiltinFloorplan(o.seed * 7919ULL + s, o.width_m, o.height_m, o.resolution_m_per_px);
    const auto clear = ClearanceMap(fp);
    WriteScene(set_f + "/" + name, fp,
               SampleChunks(fp, clear, o.chunks_per_scene, ChunkOptions{}, rng), o.f_w);
    WriteScene(set_t + "/" + name, fp,
               SampleTrajectory(fp, clear, o.trajectory_frames, TrajectoryOptions{}, rng), o.f_w);
  }
  WriteSetFiles(set_f, scenes, o.f_w);
  WriteSetFiles(set_t, scenes, o.f_w);
  return {set_f, set_t};
}

}  // namespace floc::synth
