#pragma once
// One per-epoch run log: every Append writes one JSON line to <stem>.jsonl and the same row,
// in the same column order, to <stem>.csv, both from one column list. Each file is rewritten
// atomically, so a crash leaves the previous log whole. Torch-free.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace floc {

class RunLog {
 public:
  enum class Mode {
    kFresh,   // removes both files now; the CSV header comes with the first row
    kResume,  // appends to what is there (the CSV gets its header if it is new)
  };
  RunLog(std::string stem, std::vector<std::string> columns, Mode mode);

  // `row` holds a subset of the columns (FLOC_CHECK: no other key); a missing value, a null and
  // a NaN are written as null in the JSON line and as an empty CSV cell.
  void Append(const nlohmann::json& row) const;

  const std::vector<std::string>& columns() const { return columns_; }
  std::string jsonl_path() const { return stem_ + ".jsonl"; }
  std::string csv_path() const { return stem_ + ".csv"; }

 private:
  std::string stem_;
  std::vector<std::string> columns_;
};

}  // namespace floc
