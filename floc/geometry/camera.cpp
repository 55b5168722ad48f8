#include "floc/geometry/camera.h"

#include <fmt/format.h>

#include <cmath>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/geometry/raycast.h"

namespace floc::geometry {

std::vector<double> ColumnAnglesRad(int n, double f_w) {
  std::vector<double> a(n);
  for (int i = 0; i < n; ++i) a[i] = std::atan(((n - 1) / 2.0 - i) / (n * f_w));
  return a;
}

std::vector<float> ColumnDepths(const Floorplan& fp, const Pose2& pose, int n, double f_w,
                                double max_range_m) {
  GridView grid{fp.values().data(), fp.rows(), fp.cols(), fp.cols()};
  const double row = fp.WorldToRow(pose.y_m), col = fp.WorldToCol(pose.x_m);
  const double res = fp.resolution_m_per_px();
  const auto angles = ColumnAnglesRad(n, f_w);
  std::vector<float> depths(n);
  for (int i = 0; i < n; ++i) {
    const double px = CastRayPx(grid, row, col, pose.yaw_rad + angles[i], max_range_m / res);
    depths[i] = static_cast<float>(px * res * std::cos(angles[i]));
  }
  return depths;
}

RayOptions LoadRayOptions(const ConfigNode& node) {
  RayOptions o;
  o.num_rays = node.GetInt("num_rays", o.num_rays, 1, 361);
  o.ray_step_deg = node.GetDouble("ray_step_deg", o.ray_step_deg, 1e-3, 90.0);
  node.Refuse("f_w", "the focal length is set by the dataset's camera.yaml (F_W)");
  node.Finish();
  return o;
}

std::vector<float> RaysFromColumnDepths(const float* d, int width, const RayOptions& o) {
  if (width < 2) throw Error(fmt::format("rays: need at least 2 column depths (got {})", width));
  std::vector<float> rays(o.num_rays);
  const double mean = (o.num_rays - 1) / 2.0;
  for (int i = 0; i < o.num_rays; ++i) {
    const double a = (i - mean) * o.ray_step_deg / 180.0 * M_PI;
    double w = std::tan(a) * width * o.f_w + (width - 1) / 2.0;
    // The edge columns cover half a column beyond their centres, up to the image border: a ray
    // at the border (S3D's 9 rays over an 80 deg FOV end exactly there) takes the edge column.
    if (w >= -0.5 - 1e-9 && w < 0.0) w = 0.0;
    if (w > width - 1 && w <= width - 0.5 + 1e-9) w = width - 1;
    if (!(w >= 0.0 && w <= width - 1)) {
      throw Error(fmt::format(
          "rays: the ray at {:.1f} deg falls outside the image: a camera with F_W {} ({:.0f} "
          "deg wide) is too narrow for {} rays {} deg apart; set rays.num_rays (a Structured3D-"
          "layout set, 80 deg: --config experiments/oracle/s3d.yaml, 9 rays)",
          a * 180 / M_PI, o.f_w, 2 * std::atan(0.5 / o.f_w) * 180 / M_PI, o.num_rays,
          o.ray_step_deg));
    }
    const int i0 = std::min(static_cast<int>(std::floor(w)), width - 2);
    const double frac = w - i0;
    const double di = d[i0] * (1.0 - frac) + d[i0 + 1] * frac;
    if (!std::isfinite(di))
      throw Error(fmt::format("rays: column depth near column {} is not finite", i0));
    rays[i] = static_cast<float>(di / std::cos(a));
  }
  return rays;
}

}  // namespace floc::geometry
