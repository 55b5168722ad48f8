#pragma once
// Pinhole camera reduced to what the floorplan sees: image columns and their viewing angles.
// F_W = focal length / image width. Column i of N (0 = leftmost) looks along
// yaw + a_i, a_i = atan(((N - 1) / 2 - i) / (N F_W)); left of the axis is positive.
#include <vector>

#include "floc/geometry/floorplan.h"
#include "floc/geometry/pose.h"

namespace floc {
class ConfigNode;
}

namespace floc::geometry {

std::vector<double> ColumnAnglesRad(int num_columns, double f_w);

// Planar depth (ray length times cos a_i) of the first wall along each of `num_columns`
// columns, from the map. Rays longer than max_range_m read max_range_m * cos a_i.
std::vector<float> ColumnDepths(const Floorplan& floorplan, const Pose2& world_pose,
                                int num_columns, double f_w, double max_range_m);

struct RayOptions {
  int num_rays = 11;         // V, centred on the optical axis
  double ray_step_deg = 10;  // angle between neighbouring rays
  double f_w = 3.0 / 8.0;    // focal length / image width: the dataset's camera, never YAML
};
// num_rays, ray_step_deg; `f_w` is refused (the dataset's camera.yaml decides it).
RayOptions LoadRayOptions(const ConfigNode& node);

// The reference's get_ray_from_depth: rays left to right (clockwise) at angles
// (i - (V-1)/2) * step, each the column depth linearly interpolated at
// w = tan(a) W F_W + (W - 1) / 2, divided by cos(a). Throws when a ray falls outside the image.
std::vector<float> RaysFromColumnDepths(const float* depths, int width, const RayOptions& options);

}  // namespace floc::geometry
