#pragma once
// Files: atomic writes (temporary file + rename, so a crash never leaves a half-written
// result), whole-file reads, PNG via OpenCV, checksums.
#include <cstdint>
#include <string>
#include <vector>

namespace floc {

std::string ReadFile(const std::string& path);
void WriteFileAtomic(const std::string& path, const std::string& content);
bool FileExists(const std::string& path);
bool DirExists(const std::string& path);
void MakeDirs(const std::string& path);

// What to say of a weights file that a config names and that does not exist: the path, and for
// torchvision's ImageNet weights (a file name with "torchvision", as the paper preset's
// weights/resnet50_torchvision.pt) the script that writes them and that "" trains from scratch.
std::string MissingWeightsMessage(const std::string& path);

// 8-bit image as rows x cols x channels (1 or 3, BGR as OpenCV stores it).
struct Image8 {
  int rows = 0, cols = 0, channels = 0;
  std::vector<uint8_t> data;
};
// Reads a PNG (any channel count); throws naming the file when missing or corrupt.
Image8 ReadPng(const std::string& path);
void WritePngAtomic(const std::string& path, const Image8& image);

// FNV-1a 64-bit, for cache keys (not security).
uint64_t Fnv1a64(const void* data, size_t size, uint64_t seed = 1469598103934665603ULL);
std::string HexU64(uint64_t v);

}  // namespace floc
