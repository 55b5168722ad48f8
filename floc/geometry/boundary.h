#pragma once
// Wall boundary points with normals, from an occupancy map (map.png): what LASER's PointNet reads
// in place of vector floorplan polylines. A boundary pixel is a free pixel with a blocked
// 4-neighbour; its normal points into free space (the direction of the free pixels around it);
// points are thinned to about one per `spacing_m` per facing direction, so both faces of a wall
// keep their points, and a door (an opening in map.png) is a gap. Works the same on real Gibson
// maps and on ours. Torch-free; written by hand (OpenCV's contours give no normals and merge the
// two faces of a thin wall into one contour walk).
#include <vector>

#include "floc/geometry/floorplan.h"

namespace floc::geometry {

struct BoundaryPoint {
  double x_m = 0, y_m = 0;  // world position (the pixel centre)
  double nx = 0, ny = 0;    // unit normal, into free space
};

struct BoundaryOptions {
  double spacing_m = 0.1;    // about one point per cell of this size and facing octant
  int normal_radius_px = 3;  // the normal is the mean offset of the free pixels in this window
};

// Points in raster order of their thinning cell (deterministic). Throws floc::Error naming the
// map when it has no boundary (no wall next to free space) or spacing_m is not positive.
std::vector<BoundaryPoint> ExtractBoundaryPoints(const Floorplan& floorplan,
                                                 const BoundaryOptions& options);

}  // namespace floc::geometry
