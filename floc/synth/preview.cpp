#include "floc/synth/preview.h"

#include <fmt/format.h>

#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/data/dataset.h"
#include "floc/data/text_io.h"
#include "floc/synth/layout.h"
#include "floc/synth/scene.h"

namespace floc::synth {
namespace {

cv::Scalar TypeColour(const std::string& type) {
  static const std::map<std::string, cv::Scalar> c = {
      {"bedroom", {230, 190, 160}},      {"bathroom", {240, 230, 140}},
      {"kitchen", {120, 200, 250}},      {"living_room", {130, 170, 240}},
      {"office", {200, 200, 200}},       {"corridor", {225, 225, 225}},
      {"meeting_room", {160, 220, 160}}, {"storage", {170, 150, 140}}};
  const auto it = c.find(type);
  return it == c.end() ? cv::Scalar(255, 255, 255) : it->second;
}

void Save(const std::string& path, const cv::Mat& m) {
  std::vector<uint8_t> buf;
  if (!cv::imencode(".png", m, buf)) throw Error(path + ": PNG encoding failed");
  WriteFileAtomic(path, std::string(buf.begin(), buf.end()));
}

}  // namespace

void RequireDatasetFolder(const std::string& dir) {
  if (std::filesystem::is_directory(dir + "/layouts")) return;
  if (FileExists(dir + "/split.yaml")) {
    throw Error(fmt::format(
        "{}: a set (it holds split.yaml), not a dataset folder: give the folder written by 'floc "
        "synth dataset' that holds it and layouts/, e.g. {}",
        dir, std::filesystem::path(dir).parent_path().string()));
  }
  throw Error(fmt::format(
      "{}: not a dataset folder written by 'floc synth dataset' (it has no layouts/)", dir));
}

void WriteContactSheet(const std::string& dataset_dir, const std::string& out_png, int per_type) {
  RequireDatasetFolder(dataset_dir);
  const auto set = data::FrameSet::Open(dataset_dir + "/synth_f", "chunks");
  std::map<std::string, std::vector<std::string>> by_type;
  for (const auto& scene : set.AllScenes()) {
    const auto lines = data::ReadLines(set.SceneDir(scene) + "/rooms_eval_only.txt");
    for (size_t i = 3; i < lines.size(); i += 4) {
      const std::string type = lines[i].substr(lines[i].find(' ') + 1);
      auto& v = by_type[type];
      if (static_cast<int>(v.size()) < per_type)
        v.push_back(set.ChunkImagePath(scene, static_cast<int>(i / 4), 3));
    }
  }
  if (by_type.empty()) throw Error(dataset_dir + ": no frames to preview");
  std::vector<cv::Mat> tiles;
  for (const auto& [type, paths] : by_type) {
    for (const auto& p : paths) {
      cv::Mat img = cv::imread(p, cv::IMREAD_COLOR);
      if (img.empty()) throw Error(p + ": cannot read image");
      cv::Mat tile;
      cv::resize(img, tile, cv::Size(192, 144), 0, 0, cv::INTER_AREA);
      cv::Mat framed(tile.rows + 22, tile.cols, CV_8UC3, cv::Scalar(255, 255, 255));
      tile.copyTo(framed(cv::Rect(0, 22, tile.cols, tile.rows)));
      cv::rectangle(framed, cv::Rect(0, 0, framed.cols, 22), TypeColour(type), cv::FILLED);
      cv::putText(framed, type, cv::Point(5, 16), cv::FONT_HERSHEY_SIMPLEX, 0.5,
                  cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      tiles.push_back(framed);
    }
  }
  const int cols = 4, rows = (static_cast<int>(tiles.size()) + cols - 1) / cols;
  cv::Mat sheet(rows * (tiles[0].rows + 4), cols * (tiles[0].cols + 4), CV_8UC3,
                cv::Scalar(255, 255, 255));
  for (size_t i = 0; i < tiles.size(); ++i) {
    tiles[i].copyTo(sheet(cv::Rect(static_cast<int>(i % cols) * (tiles[0].cols + 4),
                                   static_cast<int>(i / cols) * (tiles[0].rows + 4), tiles[i].cols,
                                   tiles[i].rows)));
  }
  Save(out_png, sheet);
}

void WriteFloorplanPreview(const std::string& dataset_dir, const std::string& scene_name,
                           const std::string& out_png, const std::string& set) {
  if (set != "synth_f" && set != "synth_g" && set != "synth_t")
    throw Error(
        fmt::format("preview: the poses come from synth_f, synth_g or synth_t (got '{}')", set));
  RequireDatasetFolder(dataset_dir);
  const std::string layout_path = dataset_dir + "/layouts/" + scene_name + ".json";
  if (!FileExists(layout_path)) {
    throw Error(
        fmt::format("{}: no scene '{}' (no layouts/{}.json; --scene takes a name from {}/layouts)",
                    dataset_dir, scene_name, scene_name, dataset_dir));
  }
  const Layout layout = LoadLayout(layout_path);
  const std::string dir = dataset_dir + "/" + set + "/" + scene_name;
  if (!FileExists(dir + "/poses.txt"))
    throw Error(fmt::format("{}: no poses.txt (is scene '{}' in {}?)", dir, scene_name, set));
  const auto fp = geometry::Floorplan::LoadPng(dir + "/map.png", 0.01);
  const Scene scene = BuildScene(layout, 0, 0.01);
  if (scene.floorplan.rows() != fp.rows() || scene.floorplan.cols() != fp.cols()) {
    throw Error(fmt::format("{}: map.png does not match layouts/{}.json", dir, scene_name));
  }
  cv::Mat img(fp.rows(), fp.cols(), CV_8UC3, cv::Scalar(255, 255, 255));
  for (int r = 0; r < fp.rows(); ++r)
    for (int c = 0; c < fp.cols(); ++c) {
      const int room = scene.RoomAtPixel(r, c);
      cv::Scalar col = room >= 0 ? TypeColour(layout.rooms[room].type) : cv::Scalar(255, 255, 255);
      if (!fp.IsFree(r, c)) col = cv::Scalar(30, 30, 30);
      img.at<cv::Vec3b>(r, c) = cv::Vec3b(col[0], col[1], col[2]);
    }
  const auto poses = data::LoadPoses(dir + "/poses.txt");
  if (set == "synth_t") {
    // A trajectory: its path, an arrow every 25 frames, the first 100-frame piece in red.
    for (size_t i = 0; i + 1 < poses.size(); ++i) {
      const cv::Point2d a(fp.WorldToCol(poses[i].x_m), fp.WorldToRow(poses[i].y_m));
      const cv::Point2d b(fp.WorldToCol(poses[i + 1].x_m), fp.WorldToRow(poses[i + 1].y_m));
      cv::line(img, a, b, i < 100 ? cv::Scalar(0, 0, 220) : cv::Scalar(200, 60, 0), 3, cv::LINE_AA);
    }
  }
  for (size_t i = 0; i < poses.size(); i += set == "synth_t" ? 25 : 1) {
    const cv::Point2d a(fp.WorldToCol(poses[i].x_m), fp.WorldToRow(poses[i].y_m));
    const cv::Point2d b =
        a + cv::Point2d(std::cos(poses[i].yaw_rad), std::sin(poses[i].yaw_rad)) * 25.0;
    // Chunks: the reference view (the last of 4) red; a trajectory: every arrow blue.
    const bool reference = set != "synth_t" && i % 4 == 3;
    cv::arrowedLine(img, a, b, reference ? cv::Scalar(0, 0, 220) : cv::Scalar(200, 60, 0), 2,
                    cv::LINE_AA, 0, 0.35);
  }
  for (size_t k = 0; k < layout.rooms.size(); ++k) {
    double cx = 0, cy = 0;
    for (const auto& p : layout.rooms[k].polygon) {
      cx += p[0];
      cy += p[1];
    }
    cx /= layout.rooms[k].polygon.size();
    cy /= layout.rooms[k].polygon.size();
    cv::putText(
        img, layout.rooms[k].type,
        cv::Point(static_cast<int>(fp.WorldToCol(cx)) - 40, static_cast<int>(fp.WorldToRow(cy))),
        cv::FONT_HERSHEY_SIMPLEX, 0.7, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
  }
  cv::Mat small;
  const double s = std::min(1.0, 1000.0 / std::max(img.cols, img.rows));
  cv::resize(img, small, cv::Size(), s, s, cv::INTER_AREA);
  Save(out_png, small);
}

}  // namespace floc::synth
