#pragma once
// Pictures of a synthetic dataset for a person: a contact sheet of frames labelled with the
// room type they were taken in, and a floorplan coloured by room type with camera poses drawn.
#include <string>

namespace floc::synth {

// Throws naming `dir` unless it is a dataset folder of `floc synth dataset` (it holds layouts/);
// a set folder (split.yaml) is told to give its parent.
void RequireDatasetFolder(const std::string& dir);
// Up to `per_type` reference frames of synth_f per room type, in a grid.
void WriteContactSheet(const std::string& dataset_dir, const std::string& out_png,
                       int per_type = 2);
// One scene: rooms coloured by type, walls from map.png, the poses of `set` (synth_f or synth_g:
// every pose as an arrow; synth_t: the trajectory's path, its first 100-frame piece in red, an
// arrow every 25 frames).
void WriteFloorplanPreview(const std::string& dataset_dir, const std::string& scene,
                           const std::string& out_png, const std::string& set = "synth_f");

}  // namespace floc::synth
