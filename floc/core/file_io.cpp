#include "floc/core/file_io.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "floc/core/error.h"
#include "floc/core/png16.h"

namespace floc {
namespace fs = std::filesystem;

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot open file", path));
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  const fs::path target(path);
  if (target.has_parent_path()) MakeDirs(target.parent_path().string());
  const std::string tmp = fmt::format("{}.tmp.{}", path, ::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(fmt::format("{}: cannot write file", tmp));
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      std::remove(tmp.c_str());
      throw Error(fmt::format("{}: write failed (disk full?)", tmp));
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw Error(fmt::format("{}: cannot rename into place: {}", path, ec.message()));
  }
}

bool FileExists(const std::string& path) { return fs::is_regular_file(path); }
bool DirExists(const std::string& path) { return fs::is_directory(path); }

void MakeDirs(const std::string& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) throw Error(fmt::format("{}: cannot create folder: {}", path, ec.message()));
}

Image8 ReadPng(const std::string& path) {
  if (!FileExists(path)) throw Error(fmt::format("{}: image file not found", path));
  cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty())
    throw Error(fmt::format("{}: cannot decode image (corrupt or not an image)", path));
  if (m.depth() != CV_8U) {
    throw Error(fmt::format("{}: expected an 8-bit image, got depth code {}", path, m.depth()));
  }
  Image8 img;
  img.rows = m.rows;
  img.cols = m.cols;
  img.channels = m.channels();
  if (!m.isContinuous()) m = m.clone();
  img.data.assign(m.data, m.data + m.total() * m.elemSize());
  return img;
}

void WritePngAtomic(const std::string& path, const Image8& image) {
  const int type = CV_8UC(image.channels);
  cv::Mat m(image.rows, image.cols, type, const_cast<uint8_t*>(image.data.data()));
  std::vector<uint8_t> buf;
  if (!cv::imencode(".png", m, buf)) throw Error(fmt::format("{}: PNG encoding failed", path));
  WriteFileAtomic(path, std::string(buf.begin(), buf.end()));
}

void WritePng16Atomic(const std::string& path, int rows, int cols, const std::vector<uint16_t>& v) {
  if (v.size() != static_cast<size_t>(rows) * cols)
    throw Error(fmt::format("{}: {} values for a {} x {} image", path, v.size(), rows, cols));
  cv::Mat m(rows, cols, CV_16UC1, const_cast<uint16_t*>(v.data()));
  std::vector<uint8_t> buf;
  if (!cv::imencode(".png", m, buf)) throw Error(fmt::format("{}: PNG encoding failed", path));
  WriteFileAtomic(path, std::string(buf.begin(), buf.end()));
}

std::vector<uint16_t> ReadPng16(const std::string& path, int* rows, int* cols) {
  const cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty()) throw Error(fmt::format("{}: cannot read the PNG (missing or corrupt)", path));
  if (m.type() != CV_16UC1)
    throw Error(fmt::format("{}: expected one 16-bit channel (depth in mm)", path));
  *rows = m.rows;
  *cols = m.cols;
  std::vector<uint16_t> v(static_cast<size_t>(m.rows) * m.cols);
  for (int r = 0; r < m.rows; ++r)
    std::copy(m.ptr<uint16_t>(r), m.ptr<uint16_t>(r) + m.cols,
              v.begin() + static_cast<size_t>(r) * m.cols);
  return v;
}

uint64_t Fnv1a64(const void* data, size_t size, uint64_t seed) {
  const auto* p = static_cast<const uint8_t*>(data);
  uint64_t h = seed;
  for (size_t i = 0; i < size; ++i) {
    h ^= p[i];
    h *= 1099511628211ULL;
  }
  return h;
}

std::string HexU64(uint64_t v) { return fmt::format("{:016x}", v); }

std::string MissingWeightsMessage(const std::string& path) {
  std::string m = "'" + path + "' does not exist";
  const size_t slash = path.find_last_of('/');
  const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  if (name.find("torchvision") != std::string::npos) {
    m += " (torchvision's ImageNet weights: python3 scripts/export_torchvision_resnet.py --out " +
         path + " writes them where torch and torchvision are installed; \"\" trains from scratch)";
  }
  return m;
}

}  // namespace floc
