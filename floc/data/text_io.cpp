#include "floc/data/text_io.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include "floc/core/error.h"
#include "floc/core/file_io.h"

namespace floc::data {

std::vector<double> ParseNumbers(const std::string& line, const std::string& file, int line_no) {
  std::vector<double> out;
  const char* p = line.c_str();
  while (true) {
    while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n' || *p == ',') ++p;
    if (*p == '\0') break;
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(p, &end);
    if (end == p || (*end != '\0' && *end != ' ' && *end != '\t' && *end != '\r' && *end != '\n' &&
                     *end != ',')) {
      const char* q = p;
      while (*q && *q != ' ' && *q != '\t') ++q;
      throw Error(fmt::format("{}:{}: '{}' is not a number", file, line_no, std::string(p, q)));
    }
    if (!std::isfinite(v)) {
      throw Error(fmt::format("{}:{}: value {} is not finite", file, line_no, out.size() + 1));
    }
    out.push_back(v);
    p = end;
  }
  return out;
}

std::vector<std::string> ReadLines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("{}: file not found or unreadable", path));
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  while (!lines.empty() && lines.back().find_first_not_of(" \t\r") == std::string::npos)
    lines.pop_back();
  return lines;
}

std::vector<geometry::Pose2> LoadPoses(const std::string& path) {
  const auto lines = ReadLines(path);
  std::vector<geometry::Pose2> poses;
  poses.reserve(lines.size());
  for (size_t i = 0; i < lines.size(); ++i) {
    const auto v = ParseNumbers(lines[i], path, static_cast<int>(i + 1));
    if (v.size() != 3) {
      throw Error(fmt::format("{}:{}: expected 3 values 'x y yaw', got {}", path, i + 1, v.size()));
    }
    poses.push_back({v[0], v[1], v[2]});
  }
  if (poses.empty()) throw Error(fmt::format("{}: no poses", path));
  return poses;
}

std::vector<std::vector<float>> LoadDepths(const std::string& path, int columns) {
  const auto lines = ReadLines(path);
  std::vector<std::vector<float>> depths;
  depths.reserve(lines.size());
  for (size_t i = 0; i < lines.size(); ++i) {
    const auto v = ParseNumbers(lines[i], path, static_cast<int>(i + 1));
    if (static_cast<int>(v.size()) != columns) {
      throw Error(fmt::format("{}:{}: expected {} depths, got {}", path, i + 1, columns, v.size()));
    }
    depths.emplace_back(v.begin(), v.end());
  }
  return depths;
}

namespace {
std::string PoseLine(const geometry::Pose2& p) {
  return fmt::format("{:.6f} {:.6f} {:.6f}\n", p.x_m, p.y_m, p.yaw_rad);
}
}  // namespace

geometry::Pose2 QuantizePose(const geometry::Pose2& p) {
  const auto v = ParseNumbers(PoseLine(p), "<pose>", 1);
  return {v[0], v[1], v[2]};
}

void SavePoses(const std::string& path, const std::vector<geometry::Pose2>& poses) {
  std::string s;
  for (const auto& p : poses) s += PoseLine(p);
  WriteFileAtomic(path, s);
}

void SaveDepths(const std::string& path, const std::vector<std::vector<float>>& depths) {
  std::string s;
  for (const auto& d : depths) {
    for (size_t i = 0; i < d.size(); ++i) s += fmt::format(i ? " {:.6f}" : "{:.6f}", d[i]);
    s += "\n";
  }
  WriteFileAtomic(path, s);
}

}  // namespace floc::data
