#include "floc/geometry/boundary.h"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <tuple>

#include "floc/core/error.h"

namespace floc::geometry {

std::vector<BoundaryPoint> ExtractBoundaryPoints(const Floorplan& fp, const BoundaryOptions& o) {
  if (!(o.spacing_m > 0) || o.normal_radius_px < 1) {
    throw Error(fmt::format("{}: boundary points need spacing_m > 0 and normal_radius_px >= 1",
                            fp.source()));
  }
  const int rows = fp.rows(), cols = fp.cols(), rad = o.normal_radius_px;
  const double res = fp.resolution_m_per_px();
  const int cell_px = std::max(1, static_cast<int>(std::lround(o.spacing_m / res)));
  auto free_at = [&](int r, int c) { return fp.InBounds(r, c) && fp.IsFree(r, c); };
  auto blocked_at = [&](int r, int c) { return fp.InBounds(r, c) && !fp.IsFree(r, c); };
  // Per thinning key (cell row, cell col, facing octant): the pixel nearest the cell centre.
  struct Pick {
    double dist2;
    BoundaryPoint p;
  };
  std::map<std::tuple<int, int, int>, Pick> picks;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (!fp.IsFree(r, c)) continue;
      if (!blocked_at(r - 1, c) && !blocked_at(r + 1, c) && !blocked_at(r, c - 1) &&
          !blocked_at(r, c + 1))
        continue;
      double nx = 0, ny = 0;
      for (int dr = -rad; dr <= rad; ++dr)
        for (int dc = -rad; dc <= rad; ++dc)
          if (free_at(r + dr, c + dc)) {
            nx += dc;
            ny += dr;
          }
      const double len = std::hypot(nx, ny);
      if (len < 1e-9) continue;  // free all around in the window's symmetry: no facing
      nx /= len;
      ny /= len;
      const int octant =
          static_cast<int>(std::floor((std::atan2(ny, nx) + M_PI) / (M_PI / 4) + 0.5)) % 8;
      const auto key = std::make_tuple(r / cell_px, c / cell_px, octant);
      const double cr = (r / cell_px + 0.5) * cell_px, cc = (c / cell_px + 0.5) * cell_px;
      const double d2 = (r + 0.5 - cr) * (r + 0.5 - cr) + (c + 0.5 - cc) * (c + 0.5 - cc);
      auto it = picks.find(key);
      if (it != picks.end() && it->second.dist2 <= d2) continue;
      picks[key] = {d2, {fp.ColToWorld(c + 0.5), fp.RowToWorld(r + 0.5), nx, ny}};
    }
  }
  if (picks.empty())
    throw Error(
        fmt::format("{}: no wall boundary (no blocked pixel next to a free one)", fp.source()));
  std::vector<BoundaryPoint> out;
  out.reserve(picks.size());
  for (const auto& [k, v] : picks) out.push_back(v.p);
  return out;
}

}  // namespace floc::geometry
