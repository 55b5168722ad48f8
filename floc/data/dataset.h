#pragma once
// Frame sources: one reader (FrameSet) for the Gibson Floorplan Localization Dataset layouts
// (and our synthetic sets, which use them) and for Structured3D as prepared by the reference's
// helper scripts. Every layout yields scenes of frames with world poses (x, y in metres, yaw),
// optional ground-truth column depths, image paths, the map and the camera; Structured3D's
// map-pixel poses are converted to world poses once, here.
//
//   <set>/split.yaml                 train / val / test: lists of scene names
//   <set>/camera.yaml                optional: F_W, width, height, camera_height_m
//   <set>/<scene>/poses.txt          "x y yaw" per image (metres, radians)
//   <set>/<scene>/depth40.txt, depth160.txt
//   <set>/<scene>/map.png            occupancy, 255 free
//   <set>/<scene>/rgb/%05d-%d.png    chunks of L + 1 views (gibson_f / gibson_g)
//   <set>/<scene>/rgb/%05d.png       one image per step (gibson_t)
// Structured3D (layout "frames", single views: no source frames):
//   <set>/<scene>/poses_map.txt      "x_px y_px yaw roll pitch" per image (map pixels)
//   <set>/<scene>/imgs/NNN.png, depth40.txt, map.png (0.02 m/px)
// Images are never read here; callers ask for their paths.
#include <optional>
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

enum class SetLayout {
  kChunks,      // chunks of L + 1 views, the last the reference (gibson_f / gibson_g)
  kTrajectory,  // one image per step (gibson_t)
  kFrames,      // independent single views (Structured3D); source_frames() is 0
};
const char* LayoutName(SetLayout layout);
// What a Gibson-layout scene's images say of its kind: rgb/NNNNN-V.png are chunks, rgb/NNNNN.png
// trajectory steps (the first image decides); nullopt without such images.
std::optional<SetLayout> SceneImageLayout(const std::string& scene_dir);

struct SceneData {
  std::string name, dir;
  std::string poses_file;  // what the poses were read from (line i + 1 holds pose i)
  std::vector<geometry::Pose2> poses;
  std::vector<std::vector<float>> depths;  // empty unless asked for, one per pose
  int depth_columns = 0;
};

class FrameSet {
 public:
  // Reads split.yaml and camera.yaml and checks that every listed scene has its poses and
  // map.png. `layout` "auto" detects Structured3D frames (poses_map.txt), then chunks vs
  // trajectory from rgb/ file names, then from the folder name suffix (_f, _g: chunks; _t:
  // trajectory). "chunks" also accepts a Structured3D set: its frames are chunks of one view
  // (what single-frame training and evaluation read). resolution_m_per_px: the maps'
  // resolution, with which Structured3D's pixel poses become world poses.
  static FrameSet Open(const std::string& set_dir, const std::string& layout = "auto",
                       int source_frames = 3, double resolution_m_per_px = 0.01);

  const std::string& dir() const { return dir_; }
  const Split& split() const { return split_; }
  const CameraInfo& camera() const { return camera_; }
  SetLayout layout() const { return layout_; }
  int source_frames() const { return source_frames_; }  // L; chunks hold L + 1 views
  double resolution_m_per_px() const { return resolution_; }
  std::vector<std::string> AllScenes() const;

  std::string SceneDir(const std::string& scene) const { return dir_ + "/" + scene; }
  std::string MapPath(const std::string& scene) const { return SceneDir(scene) + "/map.png"; }
  std::string PosesPath(const std::string& scene) const;
  // depth_columns 0: poses only. Otherwise depth<N>.txt must exist with one line per pose.
  SceneData LoadScene(const std::string& scene, int depth_columns) const;
  // The image of view `view` of chunk `chunk` (frames: frame `chunk`, view 0).
  std::string ChunkImagePath(const std::string& scene, int chunk, int view) const;
  std::string StepImagePath(const std::string& scene, int step) const;
  bool HasImages(const std::string& scene) const;

 private:
  std::string dir_;
  Split split_;
  CameraInfo camera_;
  SetLayout layout_ = SetLayout::kChunks;
  int source_frames_ = 3;
  double resolution_ = 0.01;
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
