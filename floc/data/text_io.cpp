#include "floc/data/text_io.h"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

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

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

CsvRows ReadCsv(const std::string& path) {
  if (!FileExists(path)) throw Error(fmt::format("{}: no such file", path));
  std::stringstream in(ReadFile(path));
  CsvRows csv;
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (csv.header.empty()) {
      csv.header = SplitCsv(line);
      continue;
    }
    auto f = SplitCsv(line);
    if (f.size() != csv.header.size()) {
      throw Error(fmt::format("{}:{}: {} fields, the header has {}", path, no, f.size(),
                              csv.header.size()));
    }
    csv.rows.emplace_back(no, std::move(f));
  }
  if (csv.header.empty()) throw Error(fmt::format("{}: empty file (no header)", path));
  return csv;
}

int OptionalCsvColumn(const CsvRows& csv, const std::string& name) {
  for (size_t i = 0; i < csv.header.size(); ++i) {
    if (csv.header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

int CsvColumn(const CsvRows& csv, const std::string& name, const std::string& path) {
  const int c = OptionalCsvColumn(csv, name);
  if (c < 0) throw Error(fmt::format("{}: header has no column '{}'", path, name));
  return c;
}

int ParseIntField(const std::string& s, const std::string& where) {
  size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size())
    throw Error(fmt::format("{}: '{}' is not an integer", where, s));
  return v;
}

double ParseFiniteField(const std::string& s, const std::string& where) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size() || !std::isfinite(v))
    throw Error(fmt::format("{}: '{}' is not a finite number", where, s));
  return v;
}

}  // namespace floc::data
