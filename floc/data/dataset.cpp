#include "floc/data/dataset.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <regex>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/data/text_io.h"

namespace floc::data {
namespace fs = std::filesystem;

const std::vector<std::string>& Split::Get(const std::string& name) const {
  if (name == "train") return train;
  if (name == "val") return val;
  if (name == "test") return test;
  throw Error(fmt::format("unknown split '{}' (train, val or test)", name));
}

// The sets inside `dir` (its sub-folders holding split.yaml), sorted: a dataset folder written by
// `floc synth dataset` holds synth_f, synth_g, ...; a set is what the commands read.
static std::vector<std::string> SetsInside(const fs::path& dir) {
  std::vector<std::string> sets;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (e.is_directory(ec) && fs::exists(e.path() / "split.yaml", ec)) {
      sets.push_back(e.path().filename().string());
    }
  }
  std::sort(sets.begin(), sets.end());
  return sets;
}

Split LoadSplit(const std::string& path) {
  if (!FileExists(path)) {
    const fs::path dir = fs::path(path).parent_path();
    const std::vector<std::string> sets = SetsInside(dir);
    if (!sets.empty()) {
      throw Error(fmt::format(
          "{}: split file not found: {} is a dataset folder holding the sets {}; give one set, "
          "e.g. {}",
          path, dir.string(), fmt::join(sets, ", "), (dir / sets.front()).string()));
    }
    throw Error(fmt::format("{}: split file not found", path));
  }
  const ConfigNode c = ConfigNode::LoadFile(path);
  Split s;
  auto read = [&](const std::string& key, std::vector<std::string>* out) {
    if (!c.Has(key)) {
      c.Get<int>(key, 0);  // marks it known
      return;
    }
    const YAML::Node n = c.node()[key];
    if (!n.IsSequence() && !n.IsNull()) c.Fail(key, "must be a list of scene names");
    *out = c.Require<std::vector<std::string>>(key);
  };
  read("train", &s.train);
  read("val", &s.val);
  read("test", &s.test);
  c.Finish();
  if (s.train.empty() && s.val.empty() && s.test.empty()) {
    throw Error(fmt::format("{}: no scenes in train, val or test", path));
  }
  return s;
}

CameraInfo LoadCameraInfo(const std::string& set_dir) {
  CameraInfo cam;
  const std::string path = set_dir + "/camera.yaml";
  if (!FileExists(path)) return cam;
  const ConfigNode c = ConfigNode::LoadFile(path);
  cam.f_w = c.GetDouble("F_W", cam.f_w, 1e-3, 100.0);
  cam.width = c.GetInt("width", cam.width, 1, 100000);
  cam.height = c.GetInt("height", cam.height, 1, 100000);
  cam.camera_height_m = c.GetDouble("camera_height_m", 0.0, 0.0, 100.0);
  c.Finish();
  cam.from_file = true;
  return cam;
}

const char* LayoutName(SetLayout layout) {
  switch (layout) {
    case SetLayout::kChunks:
      return "chunks";
    case SetLayout::kTrajectory:
      return "trajectory";
    case SetLayout::kFrames:
      return "frames";
  }
  return "?";
}

std::optional<SetLayout> SceneImageLayout(const std::string& scene_dir) {
  const std::string rgb = scene_dir + "/rgb";
  if (!DirExists(rgb)) return std::nullopt;
  static const std::regex chunk_re("[0-9]{5}-[0-9]+\\.png"), step_re("[0-9]{5}\\.png");
  for (const auto& e : fs::directory_iterator(rgb)) {
    const std::string n = e.path().filename().string();
    if (std::regex_match(n, chunk_re)) return SetLayout::kChunks;
    if (std::regex_match(n, step_re)) return SetLayout::kTrajectory;
    return std::nullopt;
  }
  return std::nullopt;
}

namespace {

// A Structured3D set: its first scene has poses_map.txt.
bool HoldsFrames(const FrameSet& s) {
  const std::vector<std::string> all = s.AllScenes();
  return !all.empty() && FileExists(s.SceneDir(all.front()) + "/poses_map.txt");
}

}  // namespace

FrameSet FrameSet::Open(const std::string& set_dir, const std::string& layout, int source_frames,
                        double resolution_m_per_px) {
  if (!DirExists(set_dir)) throw Error(fmt::format("{}: dataset folder not found", set_dir));
  FrameSet s;
  s.dir_ = fs::path(set_dir).lexically_normal().string();
  if (!s.dir_.empty() && s.dir_.back() == '/') s.dir_.pop_back();
  s.source_frames_ = source_frames;
  s.resolution_ = resolution_m_per_px;
  s.split_ = LoadSplit(s.dir_ + "/split.yaml");
  s.camera_ = LoadCameraInfo(s.dir_);
  const bool frames = HoldsFrames(s);
  for (const auto& scene : s.AllScenes()) {
    const std::string d = s.SceneDir(scene);
    if (!DirExists(d)) {
      throw Error(fmt::format("{}/split.yaml: scene '{}' is listed but {} does not exist", s.dir_,
                              scene, d));
    }
    const char* poses = frames ? "poses_map.txt" : "poses.txt";
    if (!FileExists(d + "/" + poses))
      throw Error(fmt::format("{}: scene '{}' has no {}", d, scene, poses));
    if (!FileExists(d + "/map.png"))
      throw Error(fmt::format("{}: scene '{}' has no map.png", d, scene));
  }
  if (frames) {
    if (layout == "trajectory")
      throw Error(
          fmt::format("{}: a Structured3D set (poses_map.txt) has no trajectories", s.dir_));
    if (layout != "auto" && layout != "chunks" && layout != "frames")
      throw Error(
          fmt::format("unknown dataset layout '{}' (auto, chunks, trajectory or frames)", layout));
    s.layout_ = SetLayout::kFrames;
    s.source_frames_ = 0;
  } else if (layout == "frames") {
    throw Error(fmt::format("{}: layout frames needs Structured3D scenes (poses_map.txt)", s.dir_));
  } else if (layout == "chunks") {
    s.layout_ = SetLayout::kChunks;
  } else if (layout == "trajectory") {
    s.layout_ = SetLayout::kTrajectory;
  } else if (layout == "auto") {
    int votes_chunk = 0, votes_traj = 0;
    for (const auto& scene : s.AllScenes()) {
      if (!DirExists(s.SceneDir(scene) + "/rgb")) continue;
      const auto kind = SceneImageLayout(s.SceneDir(scene));
      votes_chunk += kind == SetLayout::kChunks;
      votes_traj += kind == SetLayout::kTrajectory;
      break;
    }
    const std::string base = fs::path(s.dir_).filename().string();
    if (votes_chunk)
      s.layout_ = SetLayout::kChunks;
    else if (votes_traj)
      s.layout_ = SetLayout::kTrajectory;
    else if (base.size() > 2 &&
             (base.substr(base.size() - 2) == "_f" || base.substr(base.size() - 2) == "_g"))
      s.layout_ = SetLayout::kChunks;
    else if (base.size() > 2 && base.substr(base.size() - 2) == "_t")
      s.layout_ = SetLayout::kTrajectory;
    else
      throw Error(
          fmt::format("{}: cannot tell chunks from trajectories (no rgb/ images, folder name not "
                      "*_f/_g/_t); pass the layout",
                      s.dir_));
  } else {
    throw Error(
        fmt::format("unknown dataset layout '{}' (auto, chunks, trajectory or frames)", layout));
  }
  return s;
}

std::vector<std::string> FrameSet::AllScenes() const {
  std::vector<std::string> all = split_.train;
  all.insert(all.end(), split_.val.begin(), split_.val.end());
  all.insert(all.end(), split_.test.begin(), split_.test.end());
  return all;
}

std::string FrameSet::PosesPath(const std::string& scene) const {
  return SceneDir(scene) + (layout_ == SetLayout::kFrames ? "/poses_map.txt" : "/poses.txt");
}

SceneData FrameSet::LoadScene(const std::string& scene, int depth_columns) const {
  SceneData d;
  d.name = scene;
  d.dir = SceneDir(scene);
  d.poses_file = PosesPath(scene);
  if (layout_ == SetLayout::kFrames) {
    // Map pixels -> world metres (origin at the map centre, as geometry::Floorplan), once.
    const cv::Mat map = cv::imread(MapPath(scene), cv::IMREAD_GRAYSCALE);
    if (map.empty()) throw Error(fmt::format("{}: cannot read the map", MapPath(scene)));
    for (const S3dFrame& f : LoadS3dScene(d.dir, 0).frames) {
      d.poses.push_back({(f.x_px - map.cols / 2.0) * resolution_,
                         (f.y_px - map.rows / 2.0) * resolution_, f.yaw_rad});
    }
  } else {
    d.poses = LoadPoses(d.poses_file);
  }
  if (layout_ == SetLayout::kChunks && d.poses.size() % (source_frames_ + 1) != 0) {
    throw Error(fmt::format("{}/poses.txt: {} poses is not a whole number of {}-view chunks", d.dir,
                            d.poses.size(), source_frames_ + 1));
  }
  if (depth_columns > 0) {
    const std::string path = fmt::format("{}/depth{}.txt", d.dir, depth_columns);
    d.depths = LoadDepths(path, depth_columns);
    if (d.depths.size() != d.poses.size()) {
      throw Error(
          fmt::format("{}: {} depth lines for {} poses", path, d.depths.size(), d.poses.size()));
    }
    d.depth_columns = depth_columns;
  }
  return d;
}

std::string FrameSet::ChunkImagePath(const std::string& scene, int chunk, int view) const {
  if (layout_ == SetLayout::kFrames)
    return fmt::format("{}/imgs/{:03d}.png", SceneDir(scene), chunk);
  return fmt::format("{}/rgb/{:05d}-{}.png", SceneDir(scene), chunk, view);
}

std::string FrameSet::StepImagePath(const std::string& scene, int step) const {
  return fmt::format("{}/rgb/{:05d}.png", SceneDir(scene), step);
}

bool FrameSet::HasImages(const std::string& scene) const {
  return FileExists(layout_ == SetLayout::kTrajectory ? StepImagePath(scene, 0)
                                                      : ChunkImagePath(scene, 0, 0));
}

S3dScene LoadS3dScene(const std::string& scene_dir, int depth_columns) {
  S3dScene s;
  s.dir = scene_dir;
  s.name = fs::path(scene_dir).filename().string();
  const std::string poses_path = scene_dir + "/poses_map.txt";
  const auto lines = ReadLines(poses_path);
  for (size_t i = 0; i < lines.size(); ++i) {
    const auto v = ParseNumbers(lines[i], poses_path, static_cast<int>(i + 1));
    if (v.size() != 5) {
      throw Error(fmt::format("{}:{}: expected 5 values 'x_px y_px yaw roll pitch', got {}",
                              poses_path, i + 1, v.size()));
    }
    s.frames.push_back({v[0], v[1], v[2], v[3], v[4]});
  }
  if (!FileExists(scene_dir + "/map.png"))
    throw Error(fmt::format("{}: scene has no map.png", scene_dir));
  if (depth_columns > 0) {
    const std::string path = fmt::format("{}/depth{}.txt", scene_dir, depth_columns);
    s.depths = LoadDepths(path, depth_columns);
    if (s.depths.size() != s.frames.size()) {
      throw Error(
          fmt::format("{}: {} depth lines for {} poses", path, s.depths.size(), s.frames.size()));
    }
  }
  return s;
}

}  // namespace floc::data
