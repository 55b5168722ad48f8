#pragma once
// Pictures of a synthetic dataset for a person: a contact sheet of frames labelled with the
// room type they were taken in, and a floorplan coloured by room type with camera poses drawn.
#include <string>

namespace floc::synth {

// Up to `per_type` reference frames of synth_f per room type, in a grid.
void WriteContactSheet(const std::string& dataset_dir, const std::string& out_png,
                       int per_type = 2);
// One scene of synth_f: rooms coloured by type, walls from map.png, every pose as an arrow.
void WriteFloorplanPreview(const std::string& dataset_dir, const std::string& scene,
                           const std::string& out_png);

}  // namespace floc::synth
