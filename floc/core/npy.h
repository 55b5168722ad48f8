#pragma once
// NumPy .npy read/write (format 1.0/2.0, C order, little endian) for float32, float64, int64
// and uint8 arrays, so numpy users can exchange desdfs, volumes and predictions. Written by hand:
// none of the stack's libraries reads or writes .npy.
#include <cstdint>
#include <string>
#include <vector>

namespace floc {

enum class NpyType { kFloat32, kFloat64, kInt64, kUint8 };

struct NpyArray {
  NpyType type = NpyType::kFloat32;
  std::vector<int64_t> shape;
  std::vector<uint8_t> bytes;  // raw little-endian C-order data

  int64_t size() const;
  template <typename T>
  const T* data() const {
    return reinterpret_cast<const T*>(bytes.data());
  }
  // A copy as float32, converting from any stored type.
  std::vector<float> ToFloat32() const;
};

NpyArray ReadNpy(const std::string& path);
// Writes atomically (temporary file + rename).
void WriteNpy(const std::string& path, NpyType type, const std::vector<int64_t>& shape,
              const void* data);
void WriteNpy(const std::string& path, const std::vector<int64_t>& shape,
              const std::vector<float>& data);

}  // namespace floc
