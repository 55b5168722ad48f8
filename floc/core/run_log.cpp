#include "floc/core/run_log.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <sstream>

#include "floc/core/error.h"
#include "floc/core/file_io.h"

namespace floc {
namespace {

void AppendLine(const std::string& path, const std::string& line) {
  const std::string old = FileExists(path) ? ReadFile(path) : "";
  WriteFileAtomic(path, old + line + "\n");
}

bool Missing(const nlohmann::json& v) {
  return v.is_null() || (v.is_number_float() && !std::isfinite(v.get<double>()));
}

}  // namespace

RunLog::RunLog(std::string stem, std::vector<std::string> columns, Mode mode)
    : stem_(std::move(stem)), columns_(std::move(columns)) {
  const std::set<std::string> unique(columns_.begin(), columns_.end());
  FLOC_CHECK(unique.size() == columns_.size(), "RunLog " + stem_ + ": a repeated column");
  if (mode == Mode::kFresh) {
    for (const std::string& p : {jsonl_path(), csv_path()}) {
      if (FileExists(p)) std::remove(p.c_str());
    }
  }
}

void RunLog::Append(const nlohmann::json& row) const {
  for (const auto& [key, value] : row.items()) {
    bool known = false;
    for (const std::string& c : columns_) known = known || c == key;
    FLOC_CHECK(known, "RunLog " + stem_ + ": column '" + key + "' is not in the list");
  }
  nlohmann::json line = nlohmann::json::object();
  std::string csv;
  for (size_t i = 0; i < columns_.size(); ++i) {
    const std::string& c = columns_[i];
    const bool missing = !row.contains(c) || Missing(row[c]);
    line[c] = missing ? nlohmann::json(nullptr) : row[c];
    if (i > 0) csv += ',';
    if (!missing) csv += row[c].is_string() ? row[c].get<std::string>() : row[c].dump();
  }
  AppendLine(jsonl_path(), line.dump());
  std::string header;
  if (!FileExists(csv_path())) {
    for (size_t i = 0; i < columns_.size(); ++i) header += (i > 0 ? "," : "") + columns_[i];
    header += "\n";
  }
  AppendLine(csv_path(), header + csv);
}

bool RunLogTable::Has(const std::string& column) const {
  for (const std::string& c : columns)
    if (c == column) return true;
  return false;
}

std::vector<double> RunLogTable::Numbers(const std::string& column) const {
  size_t k = 0;
  while (k < columns.size() && columns[k] != column) ++k;
  if (k == columns.size()) throw Error(fmt::format("{}: no column '{}'", path, column));
  std::vector<double> out;
  out.reserve(rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    const std::string& cell = rows[r][k];
    if (cell.empty()) {
      out.push_back(std::numeric_limits<double>::quiet_NaN());
      continue;
    }
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(cell, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != cell.size()) {
      throw Error(
          fmt::format("{}:{}: column '{}': '{}' is not a number", path, lines[r], column, cell));
    }
    out.push_back(v);
  }
  return out;
}

RunLogTable ReadRunLogCsv(const std::string& path) {
  if (!FileExists(path)) throw Error(path + ": no such file");
  RunLogTable t;
  t.path = path;
  std::istringstream in(ReadFile(path));
  auto split = [](const std::string& line) {
    std::vector<std::string> cells;
    size_t start = 0;
    for (size_t i = 0; i <= line.size(); ++i) {
      if (i == line.size() || line[i] == ',') {
        cells.push_back(line.substr(start, i - start));
        start = i + 1;
      }
    }
    return cells;
  };
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw Error(path + ": empty (no header line)");
  t.columns = split(line);
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    auto cells = split(line);
    if (cells.size() != t.columns.size()) {
      throw Error(fmt::format("{}:{}: {} cells, the header has {}", path, n, cells.size(),
                              t.columns.size()));
    }
    t.rows.push_back(std::move(cells));
    t.lines.push_back(n);
  }
  return t;
}

}  // namespace floc
