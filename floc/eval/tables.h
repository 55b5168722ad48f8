#pragma once
// The paper's tables as a library: the table specification (experiments/tables.yaml, read
// strictly: unknown keys, wrong types, unknown sets and row ids are errors naming the file and
// line), the result files each row reads, the Markdown and CSV of every table with the paper's
// numbers beside the measured ones (mean over seeds with spread, n and floors), the paired
// comparisons (bootstrap interval, McNemar) and the verdicts, which are generated from those
// comparisons. `floc tables` is a thin shell around MakeTables. Torch-free.
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace floc::eval {

struct TableMetric {
  std::string header, key;
  bool percent = true;
  bool optional = false;  // results without the key (oracle rows) show "-"
};
// The columns of a table kind: "recall" (single-frame), "tracking" or "tracking_detail" (the
// tracking results with success after 5, 10 and 20 updates and the updates to 0.5 m).
const std::vector<TableMetric>& TableMetrics(const std::string& kind);

struct TableRow {
  std::string id;      // for comparisons; the method when not given
  std::string method;  // the row's label
  // The result file relative to the run folder, "{set}" the column group's key, "{seed}" the
  // training seed's tag (floc/core/seed_name.h); empty: no result, `note` says why.
  std::string result;
  std::string note = "not implemented";
  // The paper's numbers per column group, one per metric (nullopt: not reported).
  std::map<std::string, std::vector<std::optional<double>>> paper;
  bool Seeded() const { return result.find("{seed}") != std::string::npos; }
  std::string ResultPath(const std::string& set, int seed) const;
};

struct TableSpec {
  std::string name, title, kind;
  std::vector<std::pair<std::string, std::string>> sets;  // key, label
  std::vector<TableRow> rows;
  std::vector<std::pair<std::string, std::string>> comparisons;  // row ids A, B
  const TableRow* Row(const std::string& id) const;
  // tracking or tracking_detail (the same results, more columns): its items are pieces.
  bool Tracking() const { return kind.rfind("tracking", 0) == 0; }
};

// The tables of a specification file, in file order.
std::vector<TableSpec> LoadTableSpecs(const std::string& path);
std::vector<TableSpec> ParseTableSpecs(const std::string& yaml_text, const std::string& name);

// The table named `name` of `specs`, or an error naming the spec file (`spec_path`) and the name.
const TableSpec& FindTable(const std::vector<TableSpec>& specs, const std::string& name,
                           const std::string& spec_path);

// The result files the rows of `table` read for seeds 0..seeds-1 (unseeded rows once), in row
// then set order, without repeats.
std::vector<std::string> TableResultFiles(const TableSpec& table, int seeds);

// A result JSON by its path relative to the run folder; nullopt when there is none.
using ResultReader = std::function<std::optional<nlohmann::json>(const std::string& relative)>;
ResultReader RunFolderReader(const std::string& run_dir);

struct TablesOutput {
  struct Table {
    std::string name, md, csv;
  };
  std::vector<Table> tables;
  std::string comparisons_csv;       // every paired comparison
  std::string claims_md;             // the headline comparisons with their verdicts
  std::vector<std::string> missing;  // "table / method / set: path" of each absent result
  std::vector<std::string> mixed;    // tables whose results come from several builds
};
// `run_label` names the run in the tables' text; `seeds` the training seeds of seeded rows.
TablesOutput MakeTables(const std::vector<TableSpec>& specs, const ResultReader& read,
                        const std::string& run_label, int seeds);
// <out>/<table>.md and .csv, comparisons.csv and comparisons.md, each written atomically.
void WriteTables(const TablesOutput& tables, const std::string& out_dir);

// The verdict of a comparison from its interval: "supported" (A - B > 0 excluded 0 below),
// "contradicted", or "not resolved"; a seeded row with one seed says its training noise is not
// in the interval.
std::string Verdict(double ci_low, double ci_high, bool one_seed_of_a_learned_row);

}  // namespace floc::eval
