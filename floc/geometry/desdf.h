#pragma once
// DESDF ("directional ESDF"): for every cell and each of O equiangular orientations, the
// distance in metres to the first blocked map pixel along that direction. Cell (r, c) sits at
// map pixel (t + stride r, l + stride c), where l, t are the offsets of the crop to the map's
// blocked bounding box (rounded down to the stride) and stride = cell size / map resolution.
#include <cstdint>
#include <string>
#include <vector>

#include "floc/geometry/floorplan.h"
#include "floc/geometry/raycast.h"

namespace floc {
class ConfigNode;
}

namespace floc::geometry {

struct DesdfOptions {
  int orientations = 36;      // orientation bins over 2 pi, bin o at 2 pi o / O
  double cell_size_m = 0.1;   // cell edge; must be a whole number of map pixels
  double max_range_m = 10.0;  // longer rays (and rays leaving the map) read this value
  int threads = 0;            // 0: all cores; set by the caller, not read by the loader
};
// orientations, cell_size_m, max_range_m; the caller decides `threads` (a `threads` key in the
// map is left for the caller to read or refuse).
DesdfOptions LoadDesdfOptions(const ConfigNode& node);

struct Desdf {
  int rows = 0, cols = 0, orientations = 0;
  int l_px = 0, t_px = 0, stride_px = 10;
  double cell_size_m = 0.1, max_range_m = 10.0;
  std::vector<float> values;  // [rows, cols, orientations], metres

  float at(int r, int c, int o) const {
    return values[(static_cast<size_t>(r) * cols + c) * orientations + o];
  }
  // Map pixel <-> continuous cell coordinates.
  double ColToCellX(double col) const { return (col - l_px) / stride_px; }
  double RowToCellY(double row) const { return (row - t_px) / stride_px; }
  double CellXToCol(double x) const { return x * stride_px + l_px; }
  double CellYToRow(double y) const { return y * stride_px + t_px; }
};

// The blocked bounding box rounded to the stride, as the reference crops: [l, r) x [t, b).
struct CropBox {
  int l = 0, t = 0, r = 0, b = 0;
};
CropBox BlockedCrop(const Floorplan& floorplan, int stride_px);

// Fast path: per-orientation step tables shared by all cells (every cell starts on a whole
// pixel, so its traversal is the same sequence of pixel offsets), OpenMP over cell rows.
Desdf ComputeDesdfOnGrid(const GridView& grid, double resolution_m_per_px, int stride_px,
                         const DesdfOptions& options);
// Plain implementation: one CastRayPx per ray. Reference for tests.
Desdf ComputeDesdfOnGridPlain(const GridView& grid, double resolution_m_per_px, int stride_px,
                              const DesdfOptions& options);
// Crops to the blocked bounding box and runs the fast path. Throws when the map has no wall.
Desdf ComputeDesdf(const Floorplan& floorplan, const DesdfOptions& options);
int StridePx(const Floorplan& floorplan, const DesdfOptions& options);

// Cache: <dir>/desdf.npy (float32 [rows, cols, O]) + <dir>/desdf.yaml (crop, sizes, options,
// map checksum). Loaded only when every recorded field matches; otherwise recomputed and saved.
void SaveDesdf(const std::string& dir, const Desdf& desdf, uint64_t map_checksum,
               double resolution_m_per_px);
Desdf LoadOrComputeDesdf(const Floorplan& floorplan, const DesdfOptions& options,
                         const std::string& cache_dir, bool* recomputed = nullptr);

}  // namespace floc::geometry
