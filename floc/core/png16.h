#pragma once
// One-channel 16-bit PNGs (per-pixel depth in millimetres), beside file_io's 8-bit images.
#include <cstdint>
#include <string>
#include <vector>

namespace floc {

// rows * cols values, row-major, written atomically.
void WritePng16Atomic(const std::string& path, int rows, int cols, const std::vector<uint16_t>& v);
// Reads one back; throws naming the file when missing, corrupt or not one 16-bit channel.
std::vector<uint16_t> ReadPng16(const std::string& path, int* rows, int* cols);

}  // namespace floc
