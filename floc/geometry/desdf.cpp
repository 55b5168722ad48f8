#include "floc/geometry/desdf.h"

#include <fmt/format.h>
#include <omp.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/log.h"
#include "floc/core/npy.h"

namespace floc::geometry {
namespace {

constexpr int kCacheFormat = 1;

// Pixel offsets and distances of the crossings of one orientation, from a whole-pixel start,
// up to max_px.
struct StepTable {
  std::vector<int> dr, dc;
  std::vector<int64_t> offset;  // dr * stride + dc
  std::vector<float> dist_m;
  bool row_increasing = true, col_increasing = true;
};

StepTable BuildStepTable(double angle, double max_px, double resolution, int64_t stride) {
  StepTable t;
  const double max_sq = max_px * max_px;
  TraverseCrossings(0.0, 0.0, angle, [&](double r, double q) {
    const double d_sq = r * r + q * q;
    if (d_sq > max_sq) return true;
    const int ir = static_cast<int>(std::floor(r)), iq = static_cast<int>(std::floor(q));
    t.dr.push_back(ir);
    t.dc.push_back(iq);
    t.offset.push_back(ir * stride + iq);
    t.dist_m.push_back(static_cast<float>(std::sqrt(d_sq) * resolution));
    return false;
  });
  t.row_increasing = std::sin(angle) >= 0;
  t.col_increasing = std::cos(angle) >= 0;
  return t;
}

// First step index at which start + d[k] leaves [0, n); d is monotone.
size_t FirstExit(const std::vector<int>& d, bool increasing, int start, int n) {
  if (increasing) {
    return std::partition_point(d.begin(), d.end(), [&](int v) { return start + v < n; }) -
           d.begin();
  }
  return std::partition_point(d.begin(), d.end(), [&](int v) { return start + v >= 0; }) -
         d.begin();
}

void CheckOptions(const DesdfOptions& o) {
  if (o.orientations < 1)
    throw Error(fmt::format("desdf: orientations must be >= 1 (got {})", o.orientations));
  if (!(o.cell_size_m > 0))
    throw Error(fmt::format("desdf: cell_size_m must be > 0 (got {})", o.cell_size_m));
  if (!(o.max_range_m > 0))
    throw Error(fmt::format("desdf: max_range_m must be > 0 (got {})", o.max_range_m));
}

Desdf EmptyDesdf(const GridView& grid, int stride_px, const DesdfOptions& options,
                 double resolution) {
  CheckOptions(options);
  Desdf d;
  d.rows = grid.rows / stride_px;
  d.cols = grid.cols / stride_px;
  d.orientations = options.orientations;
  d.stride_px = stride_px;
  d.cell_size_m = stride_px * resolution;
  d.max_range_m = options.max_range_m;
  if (d.rows == 0 || d.cols == 0) {
    throw Error(fmt::format("desdf: a {} x {} px grid holds no {}-px cell", grid.rows, grid.cols,
                            stride_px));
  }
  d.values.assign(static_cast<size_t>(d.rows) * d.cols * d.orientations, 0.f);
  return d;
}

}  // namespace

DesdfOptions LoadDesdfOptions(const ConfigNode& node) {
  DesdfOptions o;
  o.orientations = node.GetInt("orientations", o.orientations, 1, 3600);
  o.cell_size_m = node.GetDouble("cell_size_m", o.cell_size_m, 1e-4, 100.0);
  o.max_range_m = node.GetDouble("max_range_m", o.max_range_m, 1e-3, 1e4);
  node.Finish();
  return o;
}

int StridePx(const Floorplan& floorplan, const DesdfOptions& options) {
  const double ratio = options.cell_size_m / floorplan.resolution_m_per_px();
  const int stride = static_cast<int>(std::lround(ratio));
  if (stride < 1 || std::fabs(ratio - stride) > 1e-6) {
    throw Error(fmt::format("desdf: cell_size_m {} is not a whole number of {} m map pixels",
                            options.cell_size_m, floorplan.resolution_m_per_px()));
  }
  return stride;
}

CropBox BlockedCrop(const Floorplan& fp, int s) {
  int min_r = fp.rows(), max_r = -1, min_c = fp.cols(), max_c = -1;
  for (int r = 0; r < fp.rows(); ++r) {
    for (int c = 0; c < fp.cols(); ++c) {
      if (fp.IsFree(r, c)) continue;
      min_r = std::min(min_r, r);
      max_r = std::max(max_r, r);
      min_c = std::min(min_c, c);
      max_c = std::max(max_c, c);
    }
  }
  if (max_r < 0) {
    throw Error(fmt::format("{}: map has no wall pixel (nothing blocks a ray)", fp.source()));
  }
  CropBox b;
  b.l = min_c / s * s;
  b.t = min_r / s * s;
  // numpy slicing clips the far edge to the map.
  b.r = std::min((max_c / s + 1) * s, fp.cols());
  b.b = std::min((max_r / s + 1) * s, fp.rows());
  return b;
}

Desdf ComputeDesdfOnGrid(const GridView& grid, double resolution, int stride_px,
                         const DesdfOptions& options) {
  Desdf d = EmptyDesdf(grid, stride_px, options, resolution);
  const int O = d.orientations;
  const double max_px = options.max_range_m / resolution;
  std::vector<StepTable> tables(O);
  for (int o = 0; o < O; ++o) {
    tables[o] =
        BuildStepTable(o / static_cast<double>(O) * M_PI * 2, max_px, resolution, grid.stride);
  }
  const float max_m = static_cast<float>(options.max_range_m);
  const int64_t jobs = static_cast<int64_t>(O) * d.rows;
#pragma omp parallel for schedule(dynamic, 1) num_threads(ResolveThreads(options.threads))
  for (int64_t job = 0; job < jobs; ++job) {
    const int o = static_cast<int>(job / d.rows), r = static_cast<int>(job % d.rows);
    const StepTable& t = tables[o];
    const int row0 = r * stride_px;
    const size_t row_exit = FirstExit(t.dr, t.row_increasing, row0, grid.rows);
    const int64_t* off = t.offset.data();
    for (int c = 0; c < d.cols; ++c) {
      const int col0 = c * stride_px;
      const size_t limit = std::min(row_exit, FirstExit(t.dc, t.col_increasing, col0, grid.cols));
      const uint8_t* base = grid.values + row0 * grid.stride + col0;
      size_t k = 0;
      while (k < limit && base[off[k]] == 255) ++k;
      d.values[(static_cast<size_t>(r) * d.cols + c) * O + o] = k < limit ? t.dist_m[k] : max_m;
    }
  }
  return d;
}

Desdf ComputeDesdfOnGridPlain(const GridView& grid, double resolution, int stride_px,
                              const DesdfOptions& options) {
  Desdf d = EmptyDesdf(grid, stride_px, options, resolution);
  const double max_px = options.max_range_m / resolution;
  for (int r = 0; r < d.rows; ++r) {
    for (int c = 0; c < d.cols; ++c) {
      for (int o = 0; o < d.orientations; ++o) {
        const double theta = o / static_cast<double>(d.orientations) * M_PI * 2;
        const double px = CastRayPx(grid, r * stride_px, c * stride_px, theta, max_px);
        d.values[(static_cast<size_t>(r) * d.cols + c) * d.orientations + o] =
            static_cast<float>(px * resolution);
      }
    }
  }
  return d;
}

Desdf ComputeDesdf(const Floorplan& fp, const DesdfOptions& options) {
  CheckOptions(options);
  const int s = StridePx(fp, options);
  const CropBox box = BlockedCrop(fp, s);
  GridView grid;
  grid.values = fp.values().data() + static_cast<int64_t>(box.t) * fp.cols() + box.l;
  grid.rows = box.b - box.t;
  grid.cols = box.r - box.l;
  grid.stride = fp.cols();
  Desdf d = ComputeDesdfOnGrid(grid, fp.resolution_m_per_px(), s, options);
  d.l_px = box.l;
  d.t_px = box.t;
  return d;
}

void SaveDesdf(const std::string& dir, const Desdf& d, uint64_t map_checksum, double resolution) {
  MakeDirs(dir);
  WriteNpy(dir + "/desdf.npy", {d.rows, d.cols, d.orientations}, d.values);
  YAML::Emitter e;
  e << YAML::BeginMap;
  e << YAML::Key << "format" << YAML::Value << kCacheFormat;
  e << YAML::Key << "l" << YAML::Value << d.l_px;
  e << YAML::Key << "t" << YAML::Value << d.t_px;
  e << YAML::Key << "stride_px" << YAML::Value << d.stride_px;
  e << YAML::Key << "rows" << YAML::Value << d.rows;
  e << YAML::Key << "cols" << YAML::Value << d.cols;
  e << YAML::Key << "orientations" << YAML::Value << d.orientations;
  e << YAML::Key << "cell_size_m" << YAML::Value << d.cell_size_m;
  e << YAML::Key << "max_range_m" << YAML::Value << d.max_range_m;
  e << YAML::Key << "resolution_m_per_px" << YAML::Value << resolution;
  e << YAML::Key << "map_checksum" << YAML::Value << HexU64(map_checksum);
  e << YAML::Key << "comment" << YAML::Value
    << "desdf.npy [rows, cols, orientations] metres; cell (r, c) at map pixel (t + stride r, l + "
       "stride c)";
  e << YAML::EndMap;
  // The sidecar is written last: a cache without it is never trusted.
  WriteFileAtomic(dir + "/desdf.yaml", std::string(e.c_str()) + "\n");
}

Desdf LoadOrComputeDesdf(const Floorplan& fp, const DesdfOptions& options,
                         const std::string& cache_dir, bool* recomputed) {
  const std::string meta_path = cache_dir + "/desdf.yaml", npy_path = cache_dir + "/desdf.npy";
  const uint64_t checksum = fp.Checksum();
  const int stride = StridePx(fp, options);
  if (FileExists(meta_path) && FileExists(npy_path)) {
    std::string why;
    try {
      const YAML::Node m = YAML::LoadFile(meta_path);
      if (m["format"].as<int>() != kCacheFormat)
        why = "format changed";
      else if (m["map_checksum"].as<std::string>() != HexU64(checksum))
        why = "map changed";
      else if (m["orientations"].as<int>() != options.orientations ||
               m["stride_px"].as<int>() != stride ||
               std::fabs(m["max_range_m"].as<double>() - options.max_range_m) > 1e-9 ||
               std::fabs(m["resolution_m_per_px"].as<double>() - fp.resolution_m_per_px()) >
                   1e-12) {
        why = "options changed";
      } else {
        NpyArray a = ReadNpy(npy_path);
        Desdf d;
        d.rows = m["rows"].as<int>();
        d.cols = m["cols"].as<int>();
        d.orientations = options.orientations;
        d.l_px = m["l"].as<int>();
        d.t_px = m["t"].as<int>();
        d.stride_px = stride;
        d.cell_size_m = options.cell_size_m;
        d.max_range_m = options.max_range_m;
        if (a.shape != std::vector<int64_t>{d.rows, d.cols, d.orientations}) {
          why = "array shape does not match its sidecar";
        } else {
          d.values = a.ToFloat32();
          if (recomputed) *recomputed = false;
          spdlog::debug("desdf: loaded cache {}", cache_dir);
          return d;
        }
      }
    } catch (const YAML::Exception& e) {
      why = std::string("unreadable sidecar: ") + e.what();
    } catch (const Error& e) {
      why = e.what();
    }
    spdlog::info("desdf: cache {} not used ({}); recomputing", cache_dir, why);
  }
  Desdf d = ComputeDesdf(fp, options);
  SaveDesdf(cache_dir, d, checksum, fp.resolution_m_per_px());
  if (recomputed) *recomputed = true;
  return d;
}

}  // namespace floc::geometry
