#pragma once
// An Ego2-Map-style pre-training (Hong et al., ICCV 2023, which has no public code) for Table 6:
// each capture is aligned (InfoNCE, both directions) with the egocentric top-down map of its
// surroundings, a window of the floor's class raster (semantics.png: walls, floor, each furniture
// kind; map.png's walls / free space where a floor has none) centred on the capture position and
// turned to its heading, through a small CNN map branch with a class embedding. A flipped image
// gets its window mirrored. No reinforcement learning, no language: the objective only. Extra
// column: map_top1 (does each image pick its own map within the slice?).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "floc/core/file_io.h"
#include "floc/geometry/pose.h"
#include "pretrain/method.h"

namespace floc {
class ConfigNode;
}

namespace floc::pretrain {

struct Ego2MapOptions {
  double tau = 0.1;
  int projection_dim = 128;
  std::string maps;  // <maps>/<scene>/semantics.png or map.png
  double resolution_m_per_px = 0.01;
  int cells = 32;       // window side, in cells
  double cell_m = 0.2;  // window cell: a 6.4 m window by default
  int channels = 32;    // width of the map branch's first layer
};
// The `ego2map:` section: tau, projection_dim, maps (required), resolution_m_per_px, cells,
// cell_m, channels.
Ego2MapOptions LoadEgo2MapOptions(const ConfigNode& section);
std::shared_ptr<const MethodSpec> LoadEgo2Map(const ConfigNode& section,
                                              const PretrainOptions& common);

// A floor's class raster at map resolution: semantics.png where it exists, else map.png as 1
// (wall, blocked) / 2 (floor, free). `semantic` tells which.
struct ClassRaster {
  Image8 ids;  // one channel
  double resolution_m_per_px = 0.01;
  bool semantic = false;
};
ClassRaster LoadClassRaster(const std::string& scene_dir, double resolution_m_per_px);

// The egocentric window [cells * cells] (row-major) around a pose: row 0 lies ahead, column 0 to
// the left; cell (r, c) reads the raster's pixel (nearest) at the point (cells / 2 - r - 0.5)
// cells ahead and (c + 0.5 - cells / 2) cells to the right; 0 outside the raster. `mirror` swaps
// left and right (a flipped image).
std::vector<uint8_t> EgoWindow(const ClassRaster& raster, const geometry::Pose2& pose, int cells,
                               double cell_m, bool mirror);

}  // namespace floc::pretrain
