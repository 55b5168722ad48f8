#pragma once
// Occupancy floorplan (walls only). map.png: value 255 is free, anything else blocks a ray;
// channel 0 is read (OpenCV stores BGR, so that is the blue channel, as in the reference).
// World origin at the image centre: col = x / res + W / 2, row = y / res + H / 2.
#include <cstdint>
#include <string>
#include <vector>

namespace floc::geometry {

class Floorplan {
 public:
  Floorplan() = default;
  // `values` holds rows * cols map values (255 free).
  Floorplan(int rows, int cols, std::vector<uint8_t> values, double resolution_m_per_px);
  // Throws floc::Error naming the file when missing, corrupt or without a free pixel.
  static Floorplan LoadPng(const std::string& path, double resolution_m_per_px);
  void SavePng(const std::string& path) const;

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  double resolution_m_per_px() const { return resolution_; }
  const std::vector<uint8_t>& values() const { return values_; }
  bool InBounds(int row, int col) const {
    return row >= 0 && col >= 0 && row < rows_ && col < cols_;
  }
  bool IsFree(int row, int col) const {
    return values_[static_cast<size_t>(row) * cols_ + col] == 255;
  }
  // Free at the world point; false outside the map.
  bool IsFreeWorld(double x_m, double y_m) const;

  double WorldToCol(double x_m) const { return x_m / resolution_ + cols_ / 2.0; }
  double WorldToRow(double y_m) const { return y_m / resolution_ + rows_ / 2.0; }
  double ColToWorld(double col) const { return (col - cols_ / 2.0) * resolution_; }
  double RowToWorld(double row) const { return (row - rows_ / 2.0) * resolution_; }

  // Checksum of size, resolution and values: the DESDF cache key.
  uint64_t Checksum() const;
  std::string source() const { return source_; }

 private:
  int rows_ = 0, cols_ = 0;
  double resolution_ = 0.01;
  std::vector<uint8_t> values_;
  std::string source_ = "<memory>";
};

}  // namespace floc::geometry
