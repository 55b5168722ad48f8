#pragma once
// A small built-in benchmark so that the whole pipeline runs without any download: procedural
// floors of rectangular rooms (guillotine splits, one door per wall, a few pillars), written
// in the Gibson layout with ground-truth depths from the floorplan. The synthetic benchmark
// (no images; `floc synth dataset` writes the rendered benchmark) exists for demos, benchmarks
// and tests.
#include <cstdint>
#include <string>
#include <vector>

#include "floc/geometry/floorplan.h"
#include "floc/geometry/pose.h"

namespace floc::synth {

struct BuiltinSetOptions {
  uint64_t seed = 7;
  int num_scenes = 2;
  double width_m = 12.0, height_m = 9.0;  // outer size of each floor
  int chunks_per_scene = 40;              // builtin_f: chunks of 4 views
  int trajectory_frames = 200;            // builtin_t: frames per scene
  double resolution_m_per_px = 0.01;
  double f_w = 3.0 / 8.0;
};

// A floor with rooms: walls 0, free 255.
geometry::Floorplan MakeBuiltinFloorplan(uint64_t seed, double width_m, double height_m,
                                         double resolution_m_per_px);

// Writes <root>/builtin_f (chunks of 4, forward motion) and <root>/builtin_t (one trajectory
// per scene): map.png, poses.txt, depth40.txt, depth160.txt, split.yaml (every scene in
// test), camera.yaml. Returns the two set folders.
std::vector<std::string> WriteBuiltinSets(const std::string& root,
                                          const BuiltinSetOptions& options);

}  // namespace floc::synth
