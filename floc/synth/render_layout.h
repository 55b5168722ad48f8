#pragma once
// `floc synth render-layout`: renders a user's own layout (floc-layout-1 JSON) as one scene of a
// Gibson-layout set, as chunks of 4 views (gibson_f style) or as a trajectory (gibson_t style),
// into the split it names. A set folder may hold several such scenes: a second layout is added
// beside the first, re-rendering a scene replaces it whole, and everything is checked before
// anything is written.
#include <cstdint>
#include <string>

#include "floc/synth/renderer.h"

namespace floc::synth {

struct RenderLayoutOptions {
  std::string layout_path;  // the layout JSON
  std::string set_dir;      // the set folder (split.yaml, camera.yaml, <layout name>/)
  std::string split = "test";
  int chunks = 20;            // chunks of 4 views, when trajectory_frames is 0
  int trajectory_frames = 0;  // > 0: a trajectory of this many frames instead of chunks
  CameraModel camera;
  double noise_sigma = 2.0;
  uint64_t seed = 0;
  int threads = 0;
};

struct RenderLayoutResult {
  std::string scene;
  int images = 0;
  bool replaced = false;  // the set held a scene of that name, now replaced
};

// Throws floc::Error, before writing anything, when the layout is invalid, the split is not
// train / val / test, the layout's name is not a plain folder name, the set's camera.yaml
// differs from `camera`, or the set's other scenes are of the other kind (chunks against
// trajectories).
RenderLayoutResult RenderLayoutIntoSet(const RenderLayoutOptions& options);

}  // namespace floc::synth
