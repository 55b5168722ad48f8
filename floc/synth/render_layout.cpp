#include "floc/synth/render_layout.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/data/dataset.h"
#include "floc/synth/layout.h"
#include "floc/synth/navigation.h"
#include "floc/synth/scene.h"
#include "floc/synth/writer.h"

namespace floc::synth {
namespace {

namespace fs = std::filesystem;

void CheckCompatibleSet(const RenderLayoutOptions& o, const std::string& scene,
                        data::Split* split) {
  if (!FileExists(o.set_dir + "/split.yaml")) return;
  *split = data::LoadSplit(o.set_dir + "/split.yaml");
  const data::CameraInfo cam = data::LoadCameraInfo(o.set_dir);
  if (cam.width != o.camera.width || cam.height != o.camera.height ||
      std::fabs(cam.f_w - o.camera.f_w) > 1e-9) {
    throw Error(fmt::format(
        "{}/camera.yaml: the set's camera is {} x {} px, F_W {}; this render asks for {} x {}, "
        "F_W {} (render into another set, or give the set's camera)",
        o.set_dir, cam.width, cam.height, cam.f_w, o.camera.width, o.camera.height, o.camera.f_w));
  }
  const bool want_trajectory = o.trajectory_frames > 0;
  for (const auto* list : {&split->train, &split->val, &split->test}) {
    for (const std::string& other : *list) {
      if (other == scene) continue;
      const auto kind = data::SceneImageLayout(o.set_dir + "/" + other);
      if (kind && (*kind == data::SetLayout::kTrajectory) != want_trajectory) {
        throw Error(fmt::format(
            "{}: scene '{}' holds {}, and a set holds one kind: render the {} into another set",
            o.set_dir, other, want_trajectory ? "chunks" : "a trajectory",
            want_trajectory ? "trajectory" : "chunks"));
      }
    }
  }
}

}  // namespace

RenderLayoutResult RenderLayoutIntoSet(const RenderLayoutOptions& o) {
  if (o.split != "train" && o.split != "val" && o.split != "test")
    throw Error(fmt::format("render-layout: split must be train, val or test (got '{}')", o.split));
  const Layout layout = LoadLayout(o.layout_path);
  const std::string name = layout.name;
  if (name.empty() || name == "." || name == ".." ||
      name.find_first_of("/\\ \t\n") != std::string::npos || name[0] == '.') {
    throw Error(fmt::format(
        "{}: the layout's name '{}' names the scene folder: use letters, digits, '_' or '-'",
        o.layout_path, name));
  }
  data::Split split;
  CheckCompatibleSet(o, name, &split);

  const Scene scene = BuildScene(layout, o.seed, 0.01);
  std::mt19937_64 rng(o.seed);
  const bool trajectory = o.trajectory_frames > 0;
  const std::vector<geometry::Pose2> poses =
      trajectory
          ? SampleTrajectory(scene.floorplan, scene.clearance_m, o.trajectory_frames, {}, rng)
          : SampleChunks(scene.floorplan, scene.clearance_m, o.chunks, {}, rng);

  // The scene is written beside the set's scenes under a temporary name and renamed into
  // place, so that a failure leaves the set as it was and a re-render leaves no stale image.
  fs::create_directories(o.set_dir);
  const std::string final_dir = o.set_dir + "/" + name;
  const std::string tmp_dir = o.set_dir + "/.render-" + name + ".tmp";
  fs::remove_all(tmp_dir);
  RenderLayoutResult r;
  r.scene = name;
  try {
    r.images = WriteGibsonScene(tmp_dir, scene, poses, trajectory ? 0 : 4, o.camera, o.noise_sigma,
                                o.seed, o.threads);
    SaveLayout(tmp_dir + "/layout.json", scene.layout);
  } catch (...) {
    fs::remove_all(tmp_dir);
    throw;
  }
  r.replaced = DirExists(final_dir);
  fs::remove_all(final_dir);
  fs::rename(tmp_dir, final_dir);

  for (auto* list : {&split.train, &split.val, &split.test})
    list->erase(std::remove(list->begin(), list->end(), name), list->end());
  (o.split == "train" ? split.train : o.split == "val" ? split.val : split.test).push_back(name);
  WriteFileAtomic(o.set_dir + "/split.yaml", SplitYaml(split.train, split.val, split.test));
  WriteCamera(o.set_dir, o.camera);
  return r;
}

}  // namespace floc::synth
