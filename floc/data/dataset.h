#pragma once
// Readers for the Gibson Floorplan Localization Dataset layout (and our synthetic sets, which
// use the same layout) and for Structured3D as prepared by the reference's helper scripts.
//
//   <set>/split.yaml                 train / val / test: lists of scene names
//   <set>/camera.yaml                optional: F_W, width, height, camera_height_m
//   <set>/<scene>/poses.txt          "x y yaw" per image (metres, radians)
//   <set>/<scene>/depth40.txt, depth160.txt
//   <set>/<scene>/map.png            occupancy, 255 free
//   <set>/<scene>/rgb/%05d-%d.png    chunks of L + 1 views (gibson_f / gibson_g)
//   <set>/<scene>/rgb/%05d.png       one image per step (gibson_t)
// Images are never read here; callers ask for their paths.
#include <string>
#include <vector>

#include "floc/geometry/pose.h"

namespace floc::data {

struct Split {
  std::vector<std::string> train, val, test;
  // "train", "val" or "test"; throws for another name.
  const std::vector<std::string>& Get(const std::string& name) const;
};
Split LoadSplit(const std::string& path);

struct CameraInfo {
  double f_w = 3.0 / 8.0;  // focal length / image width (Gibson: 240 / 640)
  int width = 640, height = 480;
  double camera_height_m = 0.0;  // 0: not given
  bool from_file = false;
};
// <set>/camera.yaml when present, else the Gibson camera.
CameraInfo LoadCameraInfo(const std::string& set_dir);

enum class SetLayout { kChunks, kTrajectory };
const char* LayoutName(SetLayout layout);

struct SceneData {
  std::string name, dir;
  std::vector<geometry::Pose2> poses;
  std::vector<std::vector<float>> depths;  // empty unless asked for, one per pose
  int depth_columns = 0;
};

class GibsonSet {
 public:
  // Reads split.yaml and camera.yaml and checks that every listed scene has poses.txt and
  // map.png. `layout` "auto" detects chunks vs trajectory from rgb/ file names, then from the
  // folder name suffix (_f, _g: chunks; _t: trajectory).
  static GibsonSet Open(const std::string& set_dir, const std::string& layout = "auto",
                        int source_frames = 3);

  const std::string& dir() const { return dir_; }
  const Split& split() const { return split_; }
  const CameraInfo& camera() const { return camera_; }
  SetLayout layout() const { return layout_; }
  int source_frames() const { return source_frames_; }  // L; chunks hold L + 1 views
  std::vector<std::string> AllScenes() const;

  std::string SceneDir(const std::string& scene) const { return dir_ + "/" + scene; }
  std::string MapPath(const std::string& scene) const { return SceneDir(scene) + "/map.png"; }
  // depth_columns 0: poses only. Otherwise depth<N>.txt must exist with one line per pose.
  SceneData LoadScene(const std::string& scene, int depth_columns) const;
  std::string ChunkImagePath(const std::string& scene, int chunk, int view) const;
  std::string StepImagePath(const std::string& scene, int step) const;
  bool HasImages(const std::string& scene) const;

 private:
  std::string dir_;
  Split split_;
  CameraInfo camera_;
  SetLayout layout_ = SetLayout::kChunks;
  int source_frames_ = 3;
};

// Structured3D scene: imgs/NNN.png, poses_map.txt "x_px y_px yaw roll pitch" (map pixels),
// map.png at 0.02 m/px, depth40.txt.
struct S3dFrame {
  double x_px, y_px, yaw_rad, roll_rad, pitch_rad;
};
struct S3dScene {
  std::string name, dir;
  std::vector<S3dFrame> frames;
  std::vector<std::vector<float>> depths;
};
S3dScene LoadS3dScene(const std::string& scene_dir, int depth_columns);

}  // namespace floc::data
