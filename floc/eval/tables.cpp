#include "floc/eval/tables.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/json_file.h"
#include "floc/core/seed_name.h"
#include "floc/eval/metrics.h"
#include "floc/eval/stats.h"

namespace floc::eval {

const std::vector<TableMetric>& TableMetrics(const std::string& kind) {
  static const std::vector<TableMetric> recall = {{"R@0.1 m", "recall_0.1m"},
                                                  {"R@0.5 m", "recall_0.5m"},
                                                  {"R@1 m", "recall_1m"},
                                                  {"R@1 m 30°", "recall_1m_30deg"},
                                                  // Per-column depth error of learned rows.
                                                  {"L1 m", "l1_m", false, true}};
  // The paper's protocol scores the last 10 frames of each 100-frame piece; "after 10 frames"
  // (not in the paper) is the position error after the filter's 10th update, read from the
  // result's history_errors_m, which tells rows apart where the long pieces all succeed.
  static const std::vector<TableMetric> tracking = {
      {"R@0.2 m", "success_0.2m"},
      {"R@1 m", "success_1.0m"},
      {"RMSE(S) m", "rmse_s_m", false},
      {"RMSE(A) m", "rmse_a_m", false},
      {"R@1 m after 10 frames", "success_1.0m_h10", true, true}};
  // What separates methods where every piece converges in the end: success at each threshold
  // over the piece's scored frames and after 5, 10 and 20 filter updates, and the updates until
  // the error first falls below 0.5 m (the mean over the pieces that get there).
  static const std::vector<TableMetric> tracking_detail = [] {
    // Each threshold as the header writes it and as the result keys do.
    const std::vector<std::pair<std::string, std::string>> taus = {
        {"0.2", "0.2"}, {"0.5", "0.5"}, {"1", "1.0"}};
    std::vector<TableMetric> m;
    for (const auto& [label, key] : taus)
      m.push_back({fmt::format("R@{} m", label), fmt::format("success_{}m", key)});
    for (int k : {5, 10, 20})
      for (const auto& [label, key] : taus)
        m.push_back({fmt::format("R@{} m after {}", label, k),
                     fmt::format("success_{}m_h{}", key, k), true, true});
    m.push_back({"updates to 0.5 m", "frames_to_0.5m", false, true});
    m.push_back({"RMSE(S) m", "rmse_s_m", false});
    m.push_back({"RMSE(A) m", "rmse_a_m", false});
    return m;
  }();
  if (kind == "recall") return recall;
  if (kind == "tracking") return tracking;
  if (kind == "tracking_detail") return tracking_detail;
  throw Error(fmt::format("tables: kind '{}' (recall, tracking or tracking_detail)", kind));
}

namespace {

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

std::string Num(double v, bool percent) {
  return percent ? fmt::format("{:.1f}", 100 * v) : fmt::format("{:.2f}", v);
}
std::string Csv(const std::string& s) {
  return s.find_first_of(",\"") == std::string::npos ? s : "\"" + s + "\"";
}

// ---- the specification -------------------------------------------------------------------

std::vector<std::optional<double>> PaperNumbers(const ConfigNode& paper, const std::string& set,
                                                size_t metrics) {
  const YAML::Node v = paper.Require<YAML::Node>(set);
  if (!v.IsSequence() || v.size() > metrics) {
    paper.Fail(set,
               fmt::format("must be a list of at most {} numbers (null: not reported)", metrics));
  }
  std::vector<std::optional<double>> out;
  for (const auto& x : v) {
    if (x.IsNull()) {
      out.emplace_back();
      continue;
    }
    try {
      out.emplace_back(x.as<double>());
    } catch (const YAML::Exception&) {
      paper.Fail(set, fmt::format("holds '{}', not a number", YAML::Dump(x)));
    }
  }
  return out;
}

TableRow ParseRow(const ConfigNode& n, const TableSpec& t) {
  TableRow r;
  r.method = n.Require<std::string>("method");
  r.id = n.Get<std::string>("id", r.method);
  r.result = n.Get<std::string>("result", "");
  if (!r.result.empty() && n.Has("note"))
    n.Fail("note", "is not read for a row with a result (a note says why there is none)");
  r.note = n.Get<std::string>("note", r.note);
  const ConfigNode paper = n.Child("paper");
  const size_t metrics = TableMetrics(t.kind).size();
  for (const auto& kv : paper.node()) {
    const std::string set = kv.first.as<std::string>();
    const bool known =
        std::any_of(t.sets.begin(), t.sets.end(), [&](const auto& s) { return s.first == set; });
    if (!known) paper.Fail(set, "is not one of the table's sets");
    r.paper[set] = PaperNumbers(paper, set, metrics);
  }
  paper.Finish();
  n.Finish();
  return r;
}

TableSpec ParseTable(const ConfigNode& n, const std::string& name) {
  TableSpec t;
  t.name = name;
  t.title = n.Require<std::string>("title");
  t.kind = n.GetChoice("kind", "recall", {"recall", "tracking", "tracking_detail"});
  const ConfigNode sets = n.Child("sets");
  for (const auto& kv : sets.node()) {
    const std::string key = kv.first.as<std::string>();
    t.sets.emplace_back(key, sets.Require<std::string>(key));
  }
  if (t.sets.empty()) n.Fail("sets", "must name at least one set (key: label)");
  const YAML::Node rows = n.Require<YAML::Node>("rows");
  if (!rows.IsSequence()) n.Fail("rows", "must be a list of rows");
  for (size_t i = 0; i < rows.size(); ++i) {
    t.rows.push_back(
        ParseRow(ConfigNode(rows[i], n.file(), fmt::format("{}.rows[{}]", name, i)), t));
    for (size_t j = 0; j + 1 < t.rows.size(); ++j)
      if (t.rows[j].id == t.rows.back().id)
        n.Fail("rows", fmt::format("two rows with id '{}'", t.rows.back().id));
  }
  if (n.Has("comparisons")) {
    const YAML::Node c = n.Require<YAML::Node>("comparisons");
    for (const auto& pair : c) {
      if (!pair.IsSequence() || pair.size() != 2)
        n.Fail("comparisons", "each entry is [row id A, row id B]");
      const std::string a = pair[0].as<std::string>(), b = pair[1].as<std::string>();
      for (const auto& id : {a, b})
        if (!t.Row(id)) n.Fail("comparisons", fmt::format("no row with id '{}'", id));
      t.comparisons.emplace_back(a, b);
    }
  }
  n.Finish();
  return t;
}

std::vector<TableSpec> ParseSpecs(const ConfigNode& root) {
  std::vector<TableSpec> specs;
  for (const auto& kv : root.node()) {
    const std::string name = kv.first.as<std::string>();
    specs.push_back(ParseTable(root.Child(name), name));
  }
  root.Finish();
  if (specs.empty()) throw Error(fmt::format("{}: no table", root.file()));
  return specs;
}

}  // namespace

std::string TableRow::ResultPath(const std::string& set, int seed) const {
  return Replace(Replace(result, "{set}", set), "{seed}", SeedTag(seed));
}

const TableRow* TableSpec::Row(const std::string& id) const {
  for (const TableRow& r : rows)
    if (r.id == id) return &r;
  return nullptr;
}

std::vector<TableSpec> LoadTableSpecs(const std::string& path) {
  if (!FileExists(path)) throw Error(fmt::format("{}: no such file", path));
  return ParseSpecs(ConfigNode::LoadFile(path));
}

std::vector<TableSpec> ParseTableSpecs(const std::string& text, const std::string& name) {
  return ParseSpecs(ConfigNode::FromString(text, name));
}

const TableSpec& FindTable(const std::vector<TableSpec>& specs, const std::string& name,
                           const std::string& spec_path) {
  const auto it =
      std::find_if(specs.begin(), specs.end(), [&](const TableSpec& t) { return t.name == name; });
  if (it == specs.end()) throw Error(fmt::format("{}: no table '{}'", spec_path, name));
  return *it;
}

std::vector<std::string> TableResultFiles(const TableSpec& t, int seeds) {
  std::vector<std::string> out;
  for (int seed = 0; seed < seeds; ++seed) {
    for (const TableRow& row : t.rows) {
      if (row.result.empty() || (seed > 0 && !row.Seeded())) continue;
      for (const auto& set : t.sets) {
        const std::string path = row.ResultPath(set.first, seed);
        if (std::find(out.begin(), out.end(), path) == out.end()) out.push_back(path);
      }
    }
  }
  return out;
}

ResultReader RunFolderReader(const std::string& run) {
  return [run](const std::string& rel) -> std::optional<nlohmann::json> {
    const std::string path = run + "/" + rel;
    if (!FileExists(path)) return std::nullopt;
    return ReadJsonFile(path);
  };
}

std::string Verdict(double ci_low, double ci_high, bool one_seed) {
  std::string v = ci_low > 0 ? "supported" : ci_high < 0 ? "contradicted" : "not resolved";
  if (one_seed) v += " (one seed: training noise not in the interval)";
  return v;
}

// ---- per-item outcomes and paired comparisons ---------------------------------------------

namespace {

// A history metric success_<tau>m_h<k>: the history length k (0 when `metric` is not one).
int HistoryOf(const std::string& metric) {
  const size_t h = metric.rfind("_h");
  return metric.rfind("success_", 0) == 0 && h != std::string::npos
             ? std::stoi(metric.substr(h + 2))
             : 0;
}
// The per-piece errors after k filter updates, or null when the result has none at k.
const nlohmann::json* HistoryErrors(const nlohmann::json& r, int k) {
  if (!r.contains("history_errors_m")) return nullptr;
  const auto& h = r["history_errors_m"];
  const std::string key = std::to_string(k);
  return h.contains(key) ? &h[key] : nullptr;
}

// Per-item success of one result under a metric: recall_<tau>m (error < tau), recall_1m_30deg
// (and yaw < 30 deg), success_<tau>m (every scored frame of the piece within tau),
// success_<tau>m_h<k> (the piece's error after k filter updates within tau). Empty when the
// result carries no per-item outcomes (written before they existed).
std::vector<uint8_t> Outcomes(const nlohmann::json& r, const std::string& metric,
                              std::vector<std::string>* keys) {
  std::vector<uint8_t> out;
  keys->clear();
  if (metric.rfind("success_", 0) == 0) {
    if (!r.contains("pieces")) return out;
    const double tau = std::stod(metric.substr(8));
    const auto& p = r["pieces"];
    const int k = HistoryOf(metric);
    const nlohmann::json* hist = k > 0 ? HistoryErrors(r, k) : nullptr;
    if (k > 0 && (!hist || hist->size() != p["scene"].size())) return out;
    for (size_t i = 0; i < p["scene"].size(); ++i) {
      // After k updates the error is one number: it succeeds as a piece whose worst is it.
      const double e = hist ? (*hist)[i].get<double>() : p["worst_last_m"][i].get<double>();
      out.push_back(PieceSucceeds(e, tau));
      keys->push_back(p["scene"][i].get<std::string>() + "#" + std::to_string(i));
    }
    return out;
  }
  if (!r.contains("items")) return out;
  const bool yaw = metric == "recall_1m_30deg";
  const double tau = yaw ? 1.0 : std::stod(metric.substr(7));
  const auto& it = r["items"];
  for (size_t i = 0; i < it["error_m"].size(); ++i) {
    out.push_back(
        RecallHit(it["error_m"][i].get<double>(), it["yaw_error_deg"][i].get<double>(), tau, yaw));
    keys->push_back(it["scene"][i].get<std::string>() + "#" +
                    std::to_string(it["index"][i].get<int>()));
  }
  return out;
}

// A result's value of a metric: its key, or for a history metric the success rate of its
// pieces after k updates; nullopt when it has neither.
std::optional<nlohmann::json> MetricValue(const nlohmann::json& r, const std::string& metric) {
  if (r.contains(metric)) return r[metric];
  // frames_to_<tau>m: a tracking result's mean filter updates until the error first falls below
  // tau, over the pieces that get there (null when none does).
  if (metric.rfind("frames_to_", 0) == 0 && r.contains("frames_to_convergence")) {
    const auto& f = r["frames_to_convergence"];
    if (std::fabs(f["threshold_m"].get<double>() - std::stod(metric.substr(10))) > 1e-9)
      return std::nullopt;
    return f["converged"].get<int>() > 0 ? f["mean_frames"] : nlohmann::json();
  }
  if (HistoryOf(metric) == 0) return std::nullopt;
  std::vector<std::string> keys;
  const std::vector<uint8_t> hits = Outcomes(r, metric, &keys);
  if (hits.empty()) return std::nullopt;
  return static_cast<double>(std::count(hits.begin(), hits.end(), 1)) /
         static_cast<double>(hits.size());
}

// One row's results on one column group: a JSON per seed that has one.
struct Cell {
  std::vector<nlohmann::json> results;
  std::vector<std::string> paths;  // relative to the run folder, beside results
  std::string note;                // why there is no number ("not run ...", "not implemented")
  int n = -1, floors = -1;
};

struct Paired {
  Comparison c;
  int seeds_a = 0, seeds_b = 0, n = 0, floors = 0;
};

// The outcomes of every seed of a cell under a metric, all on the items `first` (set by the
// first cell read); false with `why` when a result has no per-item outcomes.
bool AddOutcomes(const Cell& cell, const std::string& metric, std::vector<std::string>* first,
                 std::vector<std::vector<uint8_t>>* rows, std::string* why) {
  std::vector<std::string> keys;
  for (size_t s = 0; s < cell.results.size(); ++s) {
    rows->push_back(Outcomes(cell.results[s], metric, &keys));
    if (rows->back().empty()) {
      *why = fmt::format("{} has no per-item outcomes (re-run its evaluation)", cell.paths[s]);
      return false;
    }
    if (first->empty()) *first = keys;
    if (keys != *first) {
      throw Error(
          fmt::format("tables: {} is not on the same test items as the row it is "
                      "compared with ({} / {} items)",
                      cell.paths[s], first->size(), keys.size()));
    }
  }
  return true;
}

// The paired comparison of two cells on a metric, or the reason there is none.
std::optional<Paired> Compare(const Cell& a, const Cell& b, const std::string& metric,
                              std::string* why) {
  if (a.results.empty() || b.results.empty()) {
    *why = "a row has no result";
    return std::nullopt;
  }
  PairedOutcomes p;
  std::vector<std::string> items;
  if (!AddOutcomes(a, metric, &items, &p.a, why) || !AddOutcomes(b, metric, &items, &p.b, why))
    return std::nullopt;
  std::map<std::string, int> floor_id;
  for (const auto& k : items) {
    const std::string scene = k.substr(0, k.rfind('#'));
    p.floor.push_back(floor_id.emplace(scene, static_cast<int>(floor_id.size())).first->second);
  }
  p.floors = static_cast<int>(floor_id.size());
  Paired row;
  row.c = CompareRows(p);
  row.seeds_a = static_cast<int>(p.a.size());
  row.seeds_b = static_cast<int>(p.b.size());
  row.n = static_cast<int>(items.size());
  row.floors = p.floors;
  return row;
}

std::string CommitOf(const nlohmann::json& r) {
  if (r.contains("provenance") && r["provenance"].contains("git_commit"))
    return r["provenance"]["git_commit"].get<std::string>();
  return "unknown";
}

// ---- one table -----------------------------------------------------------------------------

// The sets for which some row of `spec` has a paper number: a set without one (a bench-only
// table) gets no paper columns.
std::set<std::string> PaperSets(const TableSpec& spec) {
  std::set<std::string> out;
  for (const auto& row : spec.rows)
    for (const auto& [set, numbers] : row.paper)
      for (const auto& v : numbers)
        if (v) out.insert(set);
  return out;
}

struct TableState {
  const TableSpec& spec;
  const std::vector<TableMetric>& metrics;
  const std::set<std::string>& paper_sets;  // PaperSets(spec)
  int seeds = 1;
  std::map<std::string, std::map<std::string, Cell>> cells;  // row id -> set -> cell
  std::map<std::string, std::vector<std::string>> commits;   // commit -> result paths
  std::string md, csv;
};

// The seeds of a row whose training did not converge, and those whose model never beat its
// no-image level (a result's "learned": false, e.g. PF-net against uniform weights).
struct SeedFlags {
  std::set<int> not_converged, not_learned;
};

// Reads the results of a row on a set, flagging its seeds.
Cell ReadCell(const TableRow& row, const std::string& set, int expected, const ResultReader& read,
              const std::string& table, SeedFlags* flags, TablesOutput* out,
              std::map<std::string, std::vector<std::string>>* commits) {
  Cell cell;
  if (row.result.empty()) {
    cell.note = row.note;
    return cell;
  }
  std::string absent;
  for (int seed = 0; seed < expected; ++seed) {
    const std::string rel = row.ResultPath(set, seed);
    std::optional<nlohmann::json> r = read(rel);
    if (!r) {
      if (absent.empty()) absent = rel;
      out->missing.push_back(fmt::format("{} / {} / {}: {}", table, row.method, set, rel));
      continue;
    }
    (*commits)[CommitOf(*r)].push_back(rel);
    if (r->contains("converged") && !(*r)["converged"].get<bool>())
      flags->not_converged.insert(seed);
    if (r->contains("learned") && !(*r)["learned"].get<bool>()) flags->not_learned.insert(seed);
    const int rn = r->value("n", -1);
    if (cell.n >= 0 && rn != cell.n) {
      throw Error(fmt::format("tables: {}: the seeds of '{}' on {} have n {} and {}", table,
                              row.method, set, cell.n, rn));
    }
    cell.n = rn;
    cell.floors = r->value("floors", -1);
    cell.results.push_back(std::move(*r));
    cell.paths.push_back(rel);
  }
  if (cell.results.empty()) cell.note = fmt::format("not run ({} missing)", absent);
  return cell;
}

// The measured text of a metric over a cell's seeds, and its CSV line (empty when the cell has
// no number for the metric).
std::pair<std::string, std::string> MetricCell(const TableState& t, const TableRow& row,
                                               const std::string& set, const Cell& cell,
                                               const TableMetric& m, int expected) {
  if (!cell.note.empty()) return {cell.note, ""};
  std::vector<double> values;
  bool present = false;
  for (size_t s = 0; s < cell.results.size(); ++s) {
    const std::optional<nlohmann::json> value = MetricValue(cell.results[s], m.key);
    if (!value) {
      if (m.optional) continue;
      throw Error(fmt::format("tables: {}: {} ('{}') has no key '{}'", t.spec.name, cell.paths[s],
                              row.method, m.key));
    }
    present = true;
    if (!value->is_null()) values.push_back(value->get<double>());
  }
  if (!present) return {"-", ""};
  const SeedSummary sum = SummarizeSeeds(values);
  std::string v;
  if (values.empty()) {
    v = "n/a (no success)";
  } else if (sum.seeds == 1 && m.percent && cell.n > 0) {
    const auto ci = WilsonInterval(static_cast<int>(std::lround(sum.mean * cell.n)), cell.n);
    v = fmt::format("{} [{:.1f}, {:.1f}]", Num(sum.mean, true), 100 * ci.low, 100 * ci.high);
  } else if (sum.seeds == 1) {
    v = Num(sum.mean, m.percent);
  } else {
    v = fmt::format("{} ± {}", Num(sum.mean, m.percent), Num(sum.std, m.percent));
  }
  if (static_cast<int>(cell.results.size()) < expected)
    v += fmt::format(" ({} of {} seeds)", cell.results.size(), expected);
  std::string converged;
  for (const auto& r : cell.results) {
    if (!r.contains("converged")) continue;
    const bool c = r["converged"].get<bool>();
    converged = (converged.empty() || converged == "true") && c ? "true" : "false";
  }
  const double scale = m.percent ? 100.0 : 1.0;
  auto num = [&](double x) {
    return values.empty() ? std::string() : fmt::format("{:.6g}", scale * x);
  };
  const std::string csv =
      fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", t.spec.name, Csv(row.method), set, m.key,
                  num(sum.mean), num(sum.std), num(sum.min), num(sum.max), cell.results.size(),
                  cell.n, cell.floors < 0 ? "" : std::to_string(cell.floors), converged);
  return {v, csv};
}

std::string Header(const TableSpec& spec, const std::vector<TableMetric>& metrics,
                   const std::set<std::string>& paper_sets, const std::string& run_label) {
  const std::string unit = spec.Tracking() ? "pieces" : "frames";
  std::string md = fmt::format(
      "# {}\n\nFor each metric: the paper's number (on the dataset named below) and the one "
      "measured here (a set the paper does not report shows the measured ones only). Recall in %, "
      "RMSE and L1 in m. A measured cell is the mean over the "
      "row's training seeds ± their sample standard deviation (one seed: its 95 % Wilson "
      "interval for a recall); `n` counts the test {} and `floors` the test floors each "
      "number rests on. Generated by `floc tables` from {}.\n\n",
      spec.title, unit, run_label);
  for (const auto& [key, label] : spec.sets) md += fmt::format("- `{}`: {}\n", key, label);
  md += "\n";
  std::string head = "| Method | seeds |", rule = "|---|---:|";
  for (const auto& set : spec.sets) {
    head += fmt::format(" {} n (floors) |", set.first);
    rule += "---:|";
    const bool paper = paper_sets.count(set.first) > 0;
    for (const auto& m : metrics) {
      if (paper) {
        head += fmt::format(" {} {} paper |", set.first, m.header);
        rule += "---:|";
      }
      head += fmt::format(" {} {} measured |", set.first, m.header);
      rule += "---:|";
    }
  }
  return md + head + "\n" + rule + "\n";
}

void AddRow(TableState* t, const TableRow& row, const ResultReader& read, TablesOutput* out) {
  const int expected = row.Seeded() ? t->seeds : 1;
  SeedFlags flags;
  int seeds_seen = 0;
  std::string cols;
  for (const auto& set : t->spec.sets) {
    Cell& cell = t->cells[row.id][set.first] =
        ReadCell(row, set.first, expected, read, t->spec.name, &flags, out, &t->commits);
    seeds_seen = std::max(seeds_seen, static_cast<int>(cell.results.size()));
    cols += cell.results.empty() ? " - |"
                                 : fmt::format(" {} ({}) |", cell.n,
                                               cell.floors < 0 ? "?" : std::to_string(cell.floors));
    const auto paper = row.paper.find(set.first);
    const bool paper_cols = t->paper_sets.count(set.first) > 0;
    for (size_t k = 0; k < t->metrics.size(); ++k) {
      const TableMetric& m = t->metrics[k];
      std::string p = "-";
      if (paper != row.paper.end() && k < paper->second.size() && paper->second[k])
        p = m.percent ? fmt::format("{:.1f}", *paper->second[k])
                      : fmt::format("{:.2f}", *paper->second[k]);
      const auto [v, csv] = MetricCell(*t, row, set.first, cell, m, expected);
      cols += paper_cols ? fmt::format(" {} | {} |", p, v) : fmt::format(" {} |", v);
      t->csv += csv;
    }
  }
  std::string label = row.method;
  // A model that never beat its no-image level, or whose val loss still improved at its last
  // epoch, is marked where it is read.
  auto mark = [&](const char* what, const std::set<int>& seeds) {
    return expected == 1 ? fmt::format(" ({})", what)
                         : fmt::format(" ({}: {} of {} seeds)", what, seeds.size(), expected);
  };
  if (!flags.not_learned.empty()) {
    label += mark("did not learn", flags.not_learned);
  } else if (!flags.not_converged.empty()) {
    label += mark("not converged", flags.not_converged);
  }
  t->md += fmt::format("| {} | {} |", label, seeds_seen == 0 ? "-" : std::to_string(seeds_seen)) +
           cols + "\n";
}

bool Headline(const std::string& key) {
  return key == "recall_1m" || key == "success_1.0m" || key == "success_0.2m" ||
         key == "success_1.0m_h10";
}

void AddComparisons(TableState* t, TablesOutput* out) {
  const TableSpec& spec = t->spec;
  if (spec.comparisons.empty()) return;
  t->md += fmt::format(
      "\n## Paired comparisons\n\nDifference A − B of the seed-mean recall (points of %), "
      "its 95 % bootstrap interval (test floors and seeds resampled, 2,000 times) and "
      "McNemar's exact p over the seed-paired {} (pooled); ✱: the interval excludes 0.\n\n"
      "| A | B | set | metric | A − B | 95 % interval | p (McNemar) | seeds A / B | n "
      "(floors) |\n"
      "|---|---|---|---|---:|---|---:|---:|---:|\n",
      spec.Tracking() ? "pieces" : "frames");
  for (const auto& [ia, ib] : spec.comparisons) {
    const TableRow &ra = *spec.Row(ia), &rb = *spec.Row(ib);
    for (const auto& set : spec.sets) {
      for (const auto& m : t->metrics) {
        if (!m.percent) continue;  // RMSE has no per-item success
        std::string why;
        const auto c = Compare(t->cells[ia][set.first], t->cells[ib][set.first], m.key, &why);
        if (!c) {
          t->md += fmt::format("| {} | {} | {} | {} | n/a ({}) | | | | |\n", ra.method, rb.method,
                               set.first, m.header, why);
          continue;
        }
        const Comparison& r = c->c;
        t->md += fmt::format(
            "| {} | {} | {} | {} | {:+.1f}{} | [{:+.1f}, {:+.1f}] | {:.3g} | {} / {} | {} ({}) "
            "|\n",
            ra.method, rb.method, set.first, m.header, 100 * r.diff, r.Outside() ? " ✱" : "",
            100 * r.ci_low, 100 * r.ci_high, r.p_mcnemar, c->seeds_a, c->seeds_b, c->n, c->floors);
        if (Headline(m.key)) {
          // One training run of a learned row: its training noise is not in the interval.
          const bool one_seed = (c->seeds_a < 2 && ra.Seeded()) || (c->seeds_b < 2 && rb.Seeded());
          out->claims_md += fmt::format(
              "| {} | {} | {} | {} | {} | {:+.1f} | [{:+.1f}, {:+.1f}] | {:.3g} | {} / {} | {} "
              "({}) | {} |\n",
              spec.name, set.first, ra.method, rb.method, m.header, 100 * r.diff, 100 * r.ci_low,
              100 * r.ci_high, r.p_mcnemar, c->seeds_a, c->seeds_b, c->n, c->floors,
              Verdict(r.ci_low, r.ci_high, one_seed));
        }
        out->comparisons_csv +=
            fmt::format("{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g}\n", spec.name, set.first, m.key,
                        Csv(ra.method), Csv(rb.method), 100 * r.diff, 100 * r.ci_low,
                        100 * r.ci_high, r.p_mcnemar);
      }
    }
  }
}

}  // namespace

TablesOutput MakeTables(const std::vector<TableSpec>& specs, const ResultReader& read,
                        const std::string& run_label, int seeds) {
  TablesOutput out;
  out.comparisons_csv = "table,set,metric,method_a,method_b,diff_mean,ci_low,ci_high,p_value\n";
  out.claims_md =
      "| table | set | A | B | metric | A − B | 95 % interval | p (McNemar) | seeds A / B | "
      "n (floors) | verdict |\n|---|---|---|---|---|---:|---|---:|---:|---:|---|\n";
  for (const TableSpec& spec : specs) {
    const std::vector<TableMetric>& metrics = TableMetrics(spec.kind);
    const std::set<std::string> paper_sets = PaperSets(spec);
    TableState t{spec,
                 metrics,
                 paper_sets,
                 seeds,
                 {},
                 {},
                 Header(spec, metrics, paper_sets, run_label),
                 "table,method,set,metric,mean,std,min,max,seeds,n,floors,converged\n"};
    for (const TableRow& row : spec.rows) AddRow(&t, row, read, &out);
    if (t.commits.size() > 1) {
      std::string what;
      for (const auto& [commit, rows] : t.commits)
        what += fmt::format("; {} ({} results, e.g. {})", commit, rows.size(), rows[0]);
      out.mixed.push_back(
          fmt::format("{} mixes the results of {} builds{}", spec.name, t.commits.size(), what));
      t.md += fmt::format("\nThe results of this table come from {} builds{}.\n", t.commits.size(),
                          what);
    }
    AddComparisons(&t, &out);
    out.tables.push_back({spec.name, t.md, t.csv});
  }
  return out;
}

void WriteTables(const TablesOutput& tables, const std::string& out) {
  MakeDirs(out);
  for (const auto& t : tables.tables) {
    WriteFileAtomic(out + "/" + t.name + ".md", t.md);
    WriteFileAtomic(out + "/" + t.name + ".csv", t.csv);
  }
  WriteFileAtomic(out + "/comparisons.csv", tables.comparisons_csv);
  WriteFileAtomic(out + "/comparisons.md", tables.claims_md);
}

}  // namespace floc::eval
