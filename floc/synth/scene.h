#pragma once
// A renderable scene built from a layout: the floorplan raster (walls only, as real floorplans),
// the room of every map pixel, each room's sampled style, the furniture boxes, and where a camera
// may stand (free of walls and furniture, with clearance).
#include <cstdint>
#include <vector>

#include "floc/geometry/floorplan.h"
#include "floc/synth/layout.h"
#include "floc/synth/style.h"

namespace floc::synth {

struct Scene {
  Layout layout;  // centred on the origin
  geometry::Floorplan floorplan;
  std::vector<int16_t> room_px;   // [rows, cols] room index, -1 outside every room
  std::vector<RoomStyle> styles;  // per room index
  std::vector<Box> boxes;
  std::vector<float> clearance_m;  // [rows, cols] distance to the nearest wall or furniture
  int RoomAtPixel(int row, int col) const {
    if (!floorplan.InBounds(row, col)) return -1;
    return room_px[static_cast<size_t>(row) * floorplan.cols() + col];
  }
  int RoomAtWorld(double x_m, double y_m) const;
};

// Rasterizes at `resolution_m_per_px` (walls black, doors cut, free 255, outside the building
// free too, as in the Gibson maps), samples styles and furniture from `seed`.
Scene BuildScene(const Layout& layout, uint64_t seed, double resolution_m_per_px);

}  // namespace floc::synth
