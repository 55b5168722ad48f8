#include "floc/core/run_log.h"

#include <cmath>
#include <cstdio>
#include <set>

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

}  // namespace floc
