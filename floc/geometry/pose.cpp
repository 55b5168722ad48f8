#include "floc/geometry/pose.h"

#include <cmath>

namespace floc::geometry {

double WrapAngle(double a) {
  const double two_pi = 2.0 * M_PI;
  double m = std::fmod(a + M_PI, two_pi);
  if (m < 0) m += two_pi;
  return m - M_PI;
}

Pose2 RelativePose(const Pose2& ref, const Pose2& src) {
  const double dx = src.x_m - ref.x_m, dy = src.y_m - ref.y_m;
  const double c = std::cos(ref.yaw_rad), s = std::sin(ref.yaw_rad);
  return {c * dx + s * dy, -s * dx + c * dy, WrapAngle(src.yaw_rad - ref.yaw_rad)};
}

double ProjectColumnToSource(const Pose2& ref, const Pose2& src, double w, double d, int width,
                             double f_w) {
  const double focal_px = width * f_w;
  const double centre = (width - 1) / 2.0;
  // Reference camera frame: x forward (depth), y to the left (columns left of centre).
  const double x_ref = d;
  const double y_ref = -(w - centre) / focal_px * x_ref;
  const double cr = std::cos(ref.yaw_rad), sr = std::sin(ref.yaw_rad);
  const double cs = std::cos(src.yaw_rad), ss = std::sin(src.yaw_rad);
  const double x_w = x_ref * cr - y_ref * sr + ref.x_m - src.x_m;
  const double y_w = x_ref * sr + y_ref * cr + ref.y_m - src.y_m;
  const double x_src = x_w * cs + y_w * ss;
  const double y_src = -x_w * ss + y_w * cs;
  return -y_src / x_src * focal_px + centre;
}

}  // namespace floc::geometry
