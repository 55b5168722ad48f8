#include "floc/core/npy.h"

#include <fmt/format.h>

#include <cstring>
#include <fstream>
#include <regex>

#include "floc/core/error.h"
#include "floc/core/file_io.h"

namespace floc {
namespace {

size_t ItemSize(NpyType t) {
  switch (t) {
    case NpyType::kFloat32:
      return 4;
    case NpyType::kFloat64:
      return 8;
    case NpyType::kInt64:
      return 8;
    case NpyType::kUint8:
      return 1;
  }
  return 0;
}

const char* Descr(NpyType t) {
  switch (t) {
    case NpyType::kFloat32:
      return "<f4";
    case NpyType::kFloat64:
      return "<f8";
    case NpyType::kInt64:
      return "<i8";
    case NpyType::kUint8:
      return "|u1";
  }
  return "";
}

}  // namespace

int64_t NpyArray::size() const {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  return n;
}

std::vector<float> NpyArray::ToFloat32() const {
  std::vector<float> out(static_cast<size_t>(size()));
  for (size_t i = 0; i < out.size(); ++i) {
    switch (type) {
      case NpyType::kFloat32:
        out[i] = data<float>()[i];
        break;
      case NpyType::kFloat64:
        out[i] = static_cast<float>(data<double>()[i]);
        break;
      case NpyType::kInt64:
        out[i] = static_cast<float>(data<int64_t>()[i]);
        break;
      case NpyType::kUint8:
        out[i] = data<uint8_t>()[i];
        break;
    }
  }
  return out;
}

NpyArray ReadNpy(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot open .npy file", path));
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, "\x93NUMPY", 6) != 0) {
    throw Error(fmt::format("{}: not a .npy file (bad magic)", path));
  }
  const int major = static_cast<unsigned char>(magic[6]);
  uint32_t header_len = 0;
  if (major == 1) {
    uint16_t len16 = 0;
    in.read(reinterpret_cast<char*>(&len16), 2);
    header_len = len16;
  } else if (major == 2 || major == 3) {
    in.read(reinterpret_cast<char*>(&header_len), 4);
  } else {
    throw Error(fmt::format("{}: unsupported .npy version {}", path, major));
  }
  std::string header(header_len, '\0');
  if (!in.read(header.data(), header_len))
    throw Error(fmt::format("{}: truncated .npy header", path));

  std::smatch m;
  if (!std::regex_search(header, m, std::regex("'descr'\\s*:\\s*'([^']+)'"))) {
    throw Error(fmt::format("{}: .npy header has no descr", path));
  }
  NpyArray a;
  const std::string descr = m[1];
  if (descr == "<f4")
    a.type = NpyType::kFloat32;
  else if (descr == "<f8")
    a.type = NpyType::kFloat64;
  else if (descr == "<i8")
    a.type = NpyType::kInt64;
  else if (descr == "|u1" || descr == "<u1")
    a.type = NpyType::kUint8;
  else
    throw Error(fmt::format(
        "{}: unsupported .npy dtype '{}' (float32, float64, int64, uint8 are read)", path, descr));
  if (std::regex_search(header, m, std::regex("'fortran_order'\\s*:\\s*True"))) {
    throw Error(fmt::format("{}: Fortran-order .npy arrays are not supported", path));
  }
  if (!std::regex_search(header, m, std::regex("'shape'\\s*:\\s*\\(([^)]*)\\)"))) {
    throw Error(fmt::format("{}: .npy header has no shape", path));
  }
  const std::string dims = m[1];
  std::regex num("[0-9]+");
  for (auto it = std::sregex_iterator(dims.begin(), dims.end(), num); it != std::sregex_iterator();
       ++it) {
    a.shape.push_back(std::stoll(it->str()));
  }
  a.bytes.resize(static_cast<size_t>(a.size()) * ItemSize(a.type));
  if (!in.read(reinterpret_cast<char*>(a.bytes.data()),
               static_cast<std::streamsize>(a.bytes.size()))) {
    throw Error(fmt::format("{}: truncated .npy data (expected {} bytes)", path, a.bytes.size()));
  }
  return a;
}

void WriteNpy(const std::string& path, NpyType type, const std::vector<int64_t>& shape,
              const void* data) {
  std::string dims;
  int64_t n = 1;
  for (int64_t d : shape) {
    dims += std::to_string(d) + ", ";
    n *= d;
  }
  if (shape.size() > 1) dims.resize(dims.size() - 2);
  if (shape.size() == 1) dims.resize(dims.size() - 1);
  std::string header =
      fmt::format("{{'descr': '{}', 'fortran_order': False, 'shape': ({}), }}", Descr(type), dims);
  // Pad so that magic + len + header is a multiple of 64, ending in '\n'.
  const size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header.push_back('\n');
  std::string out = "\x93NUMPY";
  out.push_back(1);
  out.push_back(0);
  const uint16_t len = static_cast<uint16_t>(header.size());
  out.append(reinterpret_cast<const char*>(&len), 2);
  out += header;
  out.append(static_cast<const char*>(data), static_cast<size_t>(n) * ItemSize(type));
  WriteFileAtomic(path, out);
}

void WriteNpy(const std::string& path, const std::vector<int64_t>& shape,
              const std::vector<float>& data) {
  int64_t n = 1;
  for (int64_t d : shape) n *= d;
  if (static_cast<int64_t>(data.size()) != n) {
    throw Error(fmt::format("{}: shape does not match {} values", path, data.size()));
  }
  WriteNpy(path, NpyType::kFloat32, shape, data.data());
}

}  // namespace floc
