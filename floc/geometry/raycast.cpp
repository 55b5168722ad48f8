#include "floc/geometry/raycast.h"

namespace floc::geometry {

double CastRayPx(const GridView& grid, double row, double col, double angle_rad, double max_px) {
  double result = max_px;
  const double max_sq = max_px * max_px;
  TraverseCrossings(row, col, angle_rad, [&](double r, double q) {
    const double dr = r - row, dq = q - col;
    const double d_sq = dr * dr + dq * dq;
    if (d_sq > max_sq) return true;  // result stays max_px
    if (r < 0 || q < 0 || r >= grid.rows || q >= grid.cols) return true;
    if (grid.Blocked(static_cast<int>(r), static_cast<int>(q))) {
      result = std::sqrt(d_sq);
      return true;
    }
    return false;
  });
  return result;
}

}  // namespace floc::geometry
