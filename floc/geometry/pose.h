#pragma once
// Planar poses in the world frame (metres, radians, yaw counter-clockwise from +x) and the
// reference's relative-pose and column-projection conventions.
#include <vector>

namespace floc::geometry {

struct Pose2 {
  double x_m = 0, y_m = 0, yaw_rad = 0;
};

// Wraps to [-pi, pi) exactly as (a + pi) mod 2pi - pi with a floored modulo.
double WrapAngle(double a_rad);

// The pose of `src` expressed in the frame of `ref`: (src - ref) rotated by -ref.yaw, yaw
// wrapped. This is the odometry from ref to src (the reference's get_rel_pose(ref, src)).
Pose2 RelativePose(const Pose2& ref, const Pose2& src);

// Column coordinate in a source frame of a point given in the reference frame as (column w,
// depth d) of an image with `width` columns and focal/width `f_w` (the reference's ref2src).
double ProjectColumnToSource(const Pose2& ref, const Pose2& src, double w, double d, int width,
                             double f_w);

}  // namespace floc::geometry
