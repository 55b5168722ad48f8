#include "floc/geometry/floorplan.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "floc/core/error.h"
#include "floc/core/file_io.h"

namespace floc::geometry {

Floorplan::Floorplan(int rows, int cols, std::vector<uint8_t> values, double resolution)
    : rows_(rows), cols_(cols), resolution_(resolution), values_(std::move(values)) {
  if (rows <= 0 || cols <= 0 || values_.size() != static_cast<size_t>(rows) * cols) {
    throw Error(
        fmt::format("floorplan: {} values do not fill {} x {}", values_.size(), rows, cols));
  }
  if (!(resolution > 0) || !std::isfinite(resolution)) {
    throw Error(fmt::format("floorplan: resolution must be > 0 m/px (got {})", resolution));
  }
}

Floorplan Floorplan::LoadPng(const std::string& path, double resolution) {
  const Image8 img = ReadPng(path);
  std::vector<uint8_t> values(static_cast<size_t>(img.rows) * img.cols);
  for (size_t i = 0; i < values.size(); ++i) values[i] = img.data[i * img.channels];
  if (std::none_of(values.begin(), values.end(), [](uint8_t v) { return v == 255; })) {
    throw Error(fmt::format("{}: map has no free pixel (free space must be 255)", path));
  }
  Floorplan fp(img.rows, img.cols, std::move(values), resolution);
  fp.source_ = path;
  return fp;
}

void Floorplan::SavePng(const std::string& path) const {
  Image8 img;
  img.rows = rows_;
  img.cols = cols_;
  img.channels = 1;
  img.data = values_;
  WritePngAtomic(path, img);
}

bool Floorplan::IsFreeWorld(double x_m, double y_m) const {
  const int col = static_cast<int>(std::floor(WorldToCol(x_m)));
  const int row = static_cast<int>(std::floor(WorldToRow(y_m)));
  return InBounds(row, col) && IsFree(row, col);
}

uint64_t Floorplan::Checksum() const {
  const int64_t dims[2] = {rows_, cols_};
  uint64_t h = Fnv1a64(dims, sizeof(dims));
  h = Fnv1a64(&resolution_, sizeof(resolution_), h);
  return Fnv1a64(values_.data(), values_.size(), h);
}

}  // namespace floc::geometry
