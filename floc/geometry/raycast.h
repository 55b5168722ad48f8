#pragma once
// Ray casting on an occupancy grid with the reference's exact hit definition: the ray walks
// from one grid-line crossing to the next; at each crossing point p the pixel
// (int(p.row), int(p.col)) is tested, and the first blocked one ends the ray at |p - start|.
// Axis-aligned rays step one pixel at a time from the start. Angles are counter-clockwise
// from +col toward +row. Rays leaving the grid, or longer than max_px, return max_px.
#include <cmath>
#include <cstdint>

namespace floc::geometry {

// A read-only view of map values (255 free) with a row stride.
struct GridView {
  const uint8_t* values = nullptr;
  int rows = 0, cols = 0;
  int64_t stride = 0;  // values per row
  bool Blocked(int row, int col) const { return values[row * stride + col] != 255; }
};

// Distance in pixels from (row, col) along angle_rad to the first blocked pixel.
double CastRayPx(const GridView& grid, double row, double col, double angle_rad, double max_px);

// Visits the crossing points of the reference traversal from (row, col) in order, calling
// visit(point_row, point_col) until it returns true. Shared by CastRayPx and the DESDF step
// tables so both walk exactly the same points.
template <typename Visit>
void TraverseCrossings(double row, double col, double angle_rad, Visit&& visit) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  double r = row, q = col;  // q: column
  if (c == 1.0 || c == -1.0) {
    const double step = c;
    while (true) {
      q += step;
      if (visit(r, q)) return;
    }
  }
  if (s == 1.0 || s == -1.0) {
    const double step = s;
    while (true) {
      r += step;
      if (visit(r, q)) return;
    }
  }
  const double sr = s > 0 ? 1.0 : -1.0, sc = c > 0 ? 1.0 : -1.0;
  double corner_r = sr > 0 ? std::floor(row + 1) : std::ceil(row - 1);
  double corner_c = sc > 0 ? std::floor(col + 1) : std::ceil(col - 1);
  const double t = std::tan(angle_rad);
  const bool same_sign = (sr * sc) > 0;
  while (true) {
    const double dw = corner_c - q, dh = corner_r - r;
    const double corner_ang = dh / dw;
    const bool row_first = same_sign ? t > corner_ang : t < corner_ang;
    const bool col_first = same_sign ? t < corner_ang : t > corner_ang;
    if (row_first) {
      q = q + dh / t;
      r = corner_r;
      corner_r += sr;
    } else if (col_first) {
      r = r + dw * t;
      q = corner_c;
      corner_c += sc;
    } else {
      r = corner_r;
      q = corner_c;
      corner_r += sr;
      corner_c += sc;
    }
    if (visit(r, q)) return;
  }
}

}  // namespace floc::geometry
