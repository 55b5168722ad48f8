// floc tables: the paper's tables as Markdown and CSV, the paper's reported numbers beside the
// measured ones, from experiments/tables.yaml and the result JSON files of a run folder.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "floc/cli/commands.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/json_file.h"
#include "floc/core/log.h"
#include "floc/core/seed_name.h"
#include "floc/eval/metrics.h"
#include "floc/eval/stats.h"

namespace floc::cli {
namespace {

struct Metric {
  const char* header;
  const char* key;
  bool percent;
  bool optional = false;  // results without the key (oracle rows) show "-"
};
const std::vector<Metric>& Metrics(const std::string& kind) {
  static const std::vector<Metric> recall = {{"R@0.1 m", "recall_0.1m", true},
                                             {"R@0.5 m", "recall_0.5m", true},
                                             {"R@1 m", "recall_1m", true},
                                             {"R@1 m 30°", "recall_1m_30deg", true},
                                             // Per-column depth error of learned rows.
                                             {"L1 m", "l1_m", false, true}};
  // The paper's protocol scores the last 10 frames of each 100-frame piece; "after 10 frames"
  // (not in the paper) is the position error after the filter's 10th update, read from the
  // result's history_errors_m, which tells rows apart where the long pieces all succeed.
  static const std::vector<Metric> tracking = {
      {"R@0.2 m", "success_0.2m", true},
      {"R@1 m", "success_1.0m", true},
      {"RMSE(S) m", "rmse_s_m", false},
      {"RMSE(A) m", "rmse_a_m", false},
      {"R@1 m after 10 frames", "success_1.0m_h10", true, true}};
  return kind == "tracking" ? tracking : recall;
}

std::string Num(double v, bool percent) {
  return percent ? fmt::format("{:.1f}", 100 * v) : fmt::format("{:.2f}", v);
}
std::string Paper(const YAML::Node& v, bool percent) {
  if (!v || v.IsNull()) return "-";
  return percent ? fmt::format("{:.1f}", v.as<double>()) : fmt::format("{:.2f}", v.as<double>());
}
std::string Csv(const std::string& s) {
  return s.find_first_of(",\"") == std::string::npos ? s : "\"" + s + "\"";
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

// The result file (relative to the run folder) a row reads for the column group `set` and seed:
// "{seed}" in its result is the training seed's tag (floc/core/seed_name.h: "" for seed 0, "@k"
// for the runs reproduce.sh makes for --seeds).
std::string ResultPath(const YAML::Node& row, const std::string& set, int seed) {
  return Replace(Replace(row["result"].as<std::string>(), "{set}", set), "{seed}", SeedTag(seed));
}
bool Seeded(const YAML::Node& row) {
  return row["result"] && row["result"].as<std::string>().find("{seed}") != std::string::npos;
}

YAML::Node Need(const YAML::Node& n, const std::string& key, const std::string& where) {
  if (!n[key]) throw Error(fmt::format("{}: missing key '{}'", where, key));
  return n[key];
}

// One row's results on one column group: a JSON per seed that has one.
struct Cell {
  std::vector<nlohmann::json> results;
  std::vector<std::string> paths;  // relative to the run folder, beside results
  int expected = 0;                // seeds the row should have
  std::string note;                // why there is no number ("not run ...", "not implemented")
};

// A history metric success_<tau>m_h<k>: tau and the history length k (0 when `metric` is not
// one).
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
      out.push_back(eval::PieceSucceeds(e, tau));
      keys->push_back(p["scene"][i].get<std::string>() + "#" + std::to_string(i));
    }
    return out;
  }
  if (!r.contains("items")) return out;
  const bool yaw = metric == "recall_1m_30deg";
  const double tau = yaw ? 1.0 : std::stod(metric.substr(7));
  const auto& it = r["items"];
  for (size_t i = 0; i < it["error_m"].size(); ++i) {
    out.push_back(eval::RecallHit(it["error_m"][i].get<double>(),
                                  it["yaw_error_deg"][i].get<double>(), tau, yaw));
    keys->push_back(it["scene"][i].get<std::string>() + "#" +
                    std::to_string(it["index"][i].get<int>()));
  }
  return out;
}

// A result's value of a metric: its key, or for a history metric the success rate of its
// pieces after k updates; nullopt when it has neither.
std::optional<nlohmann::json> MetricValue(const nlohmann::json& r, const std::string& metric) {
  if (r.contains(metric)) return r[metric];
  if (HistoryOf(metric) == 0) return std::nullopt;
  std::vector<std::string> keys;
  const std::vector<uint8_t> hits = Outcomes(r, metric, &keys);
  if (hits.empty()) return std::nullopt;
  return static_cast<double>(std::count(hits.begin(), hits.end(), 1)) /
         static_cast<double>(hits.size());
}

std::string SceneOf(const std::string& key) { return key.substr(0, key.rfind('#')); }

struct ComparisonRow {
  std::string set, metric, a, b;
  eval::Comparison c;
  int seeds_a = 0, seeds_b = 0, n = 0, floors = 0;
};

// The paired comparison of two cells on a metric, or the reason there is none.
std::optional<ComparisonRow> Compare(const Cell& a, const Cell& b, const std::string& metric,
                                     std::string* why) {
  if (a.results.empty() || b.results.empty()) {
    *why = "a row has no result";
    return std::nullopt;
  }
  eval::PairedOutcomes p;
  std::vector<std::string> first, keys;
  auto add = [&](const Cell& cell, std::vector<std::vector<uint8_t>>* rows) {
    for (size_t s = 0; s < cell.results.size(); ++s) {
      rows->push_back(Outcomes(cell.results[s], metric, &keys));
      if (rows->back().empty()) {
        *why = fmt::format("{} has no per-item outcomes (re-run its evaluation)", cell.paths[s]);
        return false;
      }
      if (first.empty()) first = keys;
      if (keys != first) {
        throw Error(fmt::format("tables: {} and {} are not on the same test items ({} / {})",
                                a.paths[0], cell.paths[s], first.size(), keys.size()));
      }
    }
    return true;
  };
  if (!add(a, &p.a) || !add(b, &p.b)) return std::nullopt;
  std::map<std::string, int> floor_id;
  for (const auto& k : first) {
    const auto it = floor_id.emplace(SceneOf(k), static_cast<int>(floor_id.size())).first;
    p.floor.push_back(it->second);
  }
  p.floors = static_cast<int>(floor_id.size());
  ComparisonRow row;
  row.c = eval::CompareRows(p);
  row.seeds_a = static_cast<int>(p.a.size());
  row.seeds_b = static_cast<int>(p.b.size());
  row.n = static_cast<int>(first.size());
  row.floors = p.floors;
  return row;
}

const char* CommitOf(const nlohmann::json& r) {
  static const std::string none = "unknown";
  if (r.contains("provenance") && r["provenance"].contains("git_commit"))
    return r["provenance"]["git_commit"].get_ref<const std::string&>().c_str();
  return none.c_str();
}

Runner AddTables(CLI::App& app) {
  struct Args {
    std::string spec = "experiments/tables.yaml", run, out;
    bool strict = false, list = false;
    std::string results;
    int seeds = 1;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--spec", a->spec, "Table layout and paper numbers");
  app.add_option("--run", a->run, "Run folder holding eval/*.json (runs/<preset>)");
  app.add_option("--out", a->out, "Output folder (default <run>/tables)");
  app.add_option("--seeds", a->seeds,
                 "Training seeds per learned row (result names with {seed}: seed 0 plain, seed "
                 "k with @k; default 1)")
      ->check(CLI::Range(1, 1000));
  app.add_flag("--strict", a->strict,
               "Fail when a row that should have a result has none (any seed), or when the "
               "results of one table come from builds of different commits");
  app.add_flag("--list", a->list,
               "Print the spec's table names, one per line (the one list the scripts read)");
  app.add_option("--results", a->results,
                 "Print the result files the rows of this table read, one per line, {set} and "
                 "{seed} expanded (what scripts/reproduce.sh produces)");
  return [a]() {
    if (!FileExists(a->spec)) throw Error(fmt::format("{}: no such file", a->spec));
    const YAML::Node spec = YAML::LoadFile(a->spec);
    if (a->list) {
      for (const auto& t : spec) std::cout << t.first.as<std::string>() << "\n";
      return 0;
    }
    if (!a->results.empty()) {
      const YAML::Node table = spec[a->results];
      if (!table) throw Error(fmt::format("{}: no table '{}'", a->spec, a->results));
      const std::string where = a->spec + ": " + a->results;
      std::vector<std::string> printed;
      for (int seed = 0; seed < a->seeds; ++seed) {
        for (const auto& row : Need(table, "rows", where)) {
          if (!row["result"] || (seed > 0 && !Seeded(row))) continue;
          for (const auto& set : Need(table, "sets", where)) {
            const std::string path = ResultPath(row, set.first.as<std::string>(), seed);
            if (std::find(printed.begin(), printed.end(), path) != printed.end()) continue;
            printed.push_back(path);
            std::cout << path << "\n";
          }
        }
      }
      return 0;
    }
    if (a->run.empty()) throw Error("floc tables: --run is required (or --list, --results)");
    const std::string out = a->out.empty() ? a->run + "/tables" : a->out;
    MakeDirs(out);
    std::vector<std::string> missing, mixed;
    std::string comparisons_csv =
        "table,set,metric,method_a,method_b,diff_mean,ci_low,ci_high,p_value\n";
    // The headline comparisons (R@1 m; tracking success at 1 m and 0.2 m) with a verdict.
    std::string claims_md =
        "| table | set | A | B | metric | A − B | 95 % interval | p (McNemar) | seeds A / B | "
        "n (floors) | verdict |\n|---|---|---|---|---|---:|---|---:|---:|---:|---|\n";
    for (const auto& t : spec) {
      const std::string name = t.first.as<std::string>(), where = a->spec + ": " + name;
      const YAML::Node table = t.second;
      const std::string kind = Need(table, "kind", where).as<std::string>();
      if (kind != "recall" && kind != "tracking")
        throw Error(fmt::format("{}: kind '{}' (recall or tracking)", where, kind));
      const auto& metrics = Metrics(kind);
      std::vector<std::pair<std::string, std::string>> sets;
      for (const auto& s : Need(table, "sets", where))
        sets.emplace_back(s.first.as<std::string>(), s.second.as<std::string>());
      const std::string unit = kind == "tracking" ? "pieces" : "frames";
      std::string md = fmt::format(
          "# {}\n\nFor each metric: the paper's number (on the dataset named below) and the one "
          "measured here. Recall in %, RMSE and L1 in m. A measured cell is the mean over the "
          "row's training seeds ± their sample standard deviation (one seed: its 95 % Wilson "
          "interval for a recall); `n` counts the test {} and `floors` the test floors each "
          "number rests on. Generated by `floc tables` from {}.\n\n",
          Need(table, "title", where).as<std::string>(), unit, a->run);
      for (const auto& [key, label] : sets) md += fmt::format("- `{}`: {}\n", key, label);
      md += "\n";
      std::string head = "| Method | seeds |", rule = "|---|---:|";
      for (const auto& [key, label] : sets) {
        head += fmt::format(" {} n (floors) |", key);
        rule += "---:|";
        for (const auto& m : metrics) {
          head += fmt::format(" {} {} paper | {} {} measured |", key, m.header, key, m.header);
          rule += "---:|---:|";
        }
      }
      md += head + "\n" + rule + "\n";
      std::string csv = "table,method,set,metric,mean,std,min,max,seeds,n,floors,converged\n";
      std::map<std::string, std::vector<std::string>> commits;   // commit -> rows
      std::map<std::string, std::map<std::string, Cell>> cells;  // row id -> set -> cell
      std::map<std::string, std::string> label_of;               // row id -> method
      std::map<std::string, YAML::Node> rows_of;                 // row id -> its spec
      for (const auto& row : Need(table, "rows", where)) {
        const std::string method = Need(row, "method", where).as<std::string>();
        const std::string id = row["id"] ? row["id"].as<std::string>() : method;
        if (label_of.count(id)) throw Error(fmt::format("{}: two rows with id '{}'", where, id));
        label_of[id] = method;
        rows_of.emplace(id, row);
        const int expected = Seeded(row) ? a->seeds : 1;
        std::string line = "| " + method + " |";
        int seeds_seen = 0;
        std::set<int> not_converged;  // seeds of which some result has not converged
        std::string cols;
        for (const auto& [key, label] : sets) {
          const YAML::Node paper = row["paper"] ? row["paper"][key] : YAML::Node();
          Cell& cell = cells[id][key];
          cell.expected = expected;
          if (row["result"]) {
            std::vector<std::string> absent;
            for (int seed = 0; seed < expected; ++seed) {
              const std::string rel = ResultPath(row, key, seed), path = a->run + "/" + rel;
              if (!FileExists(path)) {
                absent.push_back(rel);
                missing.push_back(fmt::format("{} / {} / {}: {}", name, method, key, path));
                continue;
              }
              cell.results.push_back(ReadJsonFile(path));
              cell.paths.push_back(rel);
              const auto& r = cell.results.back();
              commits[CommitOf(r)].push_back(rel);
              if (r.contains("converged") && !r["converged"].get<bool>())
                not_converged.insert(seed);
            }
            if (cell.results.empty()) cell.note = fmt::format("not run ({} missing)", absent[0]);
          } else {
            cell.note = row["note"] ? row["note"].as<std::string>() : "not implemented";
          }
          seeds_seen = std::max(seeds_seen, static_cast<int>(cell.results.size()));
          int n = -1, floors = -1;
          for (const auto& r : cell.results) {
            const int rn = r.value("n", -1), rf = r.value("floors", -1);
            if (n >= 0 && rn != n)
              throw Error(fmt::format("{}: the seeds of '{}' on {} have n {} and {}", where, method,
                                      key, n, rn));
            n = rn;
            floors = rf;
          }
          cols += cell.results.empty()
                      ? " - |"
                      : fmt::format(" {} ({}) |", n, floors < 0 ? "?" : std::to_string(floors));
          for (size_t k = 0; k < metrics.size(); ++k) {
            const Metric& m = metrics[k];
            const std::string p =
                paper && paper.IsSequence() && k < paper.size() ? Paper(paper[k], m.percent) : "-";
            std::string v = cell.note;
            std::vector<double> values;
            bool present = false;
            for (size_t s = 0; s < cell.results.size(); ++s) {
              const auto& r = cell.results[s];
              const std::optional<nlohmann::json> value = MetricValue(r, m.key);
              if (!value) {
                if (m.optional) continue;
                throw Error(fmt::format("{}: {} ('{}') has no key '{}'", where, cell.paths[s],
                                        method, m.key));
              }
              present = true;
              if (!value->is_null()) values.push_back(value->get<double>());
            }
            const double scale = m.percent ? 100.0 : 1.0;
            const eval::SeedSummary sum = eval::SummarizeSeeds(values);
            if (cell.note.empty()) {
              if (!present) {
                v = "-";
              } else if (values.empty()) {
                v = "n/a (no success)";
              } else if (sum.seeds == 1 && m.percent && n > 0) {
                const auto ci =
                    eval::WilsonInterval(static_cast<int>(std::lround(sum.mean * n)), n);
                v = fmt::format("{} [{:.1f}, {:.1f}]", Num(sum.mean, true), 100 * ci.low,
                                100 * ci.high);
              } else if (sum.seeds == 1) {
                v = Num(sum.mean, m.percent);
              } else {
                v = fmt::format("{} ± {}", Num(sum.mean, m.percent), Num(sum.std, m.percent));
              }
              if (static_cast<int>(cell.results.size()) < expected)
                v += fmt::format(" ({} of {} seeds)", cell.results.size(), expected);
            }
            cols += fmt::format(" {} | {} |", p, v);
            if (!cell.results.empty() && present) {
              std::string converged;
              for (const auto& r : cell.results) {
                if (!r.contains("converged")) continue;
                const bool c = r["converged"].get<bool>();
                converged = (converged.empty() || converged == "true") && c ? "true" : "false";
              }
              auto num = [&](double x) {
                return values.empty() ? std::string() : fmt::format("{:.6g}", scale * x);
              };
              csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", name, Csv(method), key,
                                 m.key, num(sum.mean), num(sum.std), num(sum.min), num(sum.max),
                                 cell.results.size(), n, floors < 0 ? "" : std::to_string(floors),
                                 converged);
            }
          }
        }
        line += fmt::format(" {} |", seeds_seen == 0 ? "-" : std::to_string(seeds_seen)) + cols;
        // A model whose val loss still improved at its last epoch is marked where it is read.
        if (!not_converged.empty()) {
          line.insert(2 + method.size(), expected == 1
                                             ? std::string(" (not converged)")
                                             : fmt::format(" (not converged: {} of {} seeds)",
                                                           not_converged.size(), expected));
        }
        md += line + "\n";
      }
      if (commits.size() > 1) {
        std::string what;
        for (const auto& [commit, rows] : commits)
          what += fmt::format("; {} ({} results, e.g. {})", commit, rows.size(), rows[0]);
        mixed.push_back(
            fmt::format("{} mixes the results of {} builds{}", name, commits.size(), what));
        md += fmt::format("\nThe results of this table come from {} builds{}.\n", commits.size(),
                          what);
      }
      // The paired comparisons the paper makes, on the test items the two rows share.
      if (table["comparisons"]) {
        md += fmt::format(
            "\n## Paired comparisons\n\nDifference A − B of the seed-mean recall (points of %), "
            "its 95 % bootstrap interval (test floors and seeds resampled, 2,000 times) and "
            "McNemar's exact p over the seed-paired {} (pooled); ✱: the interval excludes 0.\n\n"
            "| A | B | set | metric | A − B | 95 % interval | p (McNemar) | seeds A / B | n "
            "(floors) |\n"
            "|---|---|---|---|---:|---|---:|---:|---:|\n",
            unit);
        for (const auto& pair : table["comparisons"]) {
          if (!pair.IsSequence() || pair.size() != 2)
            throw Error(fmt::format("{}: comparisons: each entry is [row id A, row id B]", where));
          const std::string ia = pair[0].as<std::string>(), ib = pair[1].as<std::string>();
          for (const auto& i : {ia, ib})
            if (!label_of.count(i))
              throw Error(fmt::format("{}: comparisons: no row with id '{}'", where, i));
          for (const auto& [key, label] : sets) {
            for (const auto& m : metrics) {
              if (!m.percent) continue;  // RMSE has no per-item success
              std::string why;
              const auto c = Compare(cells[ia][key], cells[ib][key], m.key, &why);
              if (!c) {
                md += fmt::format("| {} | {} | {} | {} | n/a ({}) | | | | |\n", label_of[ia],
                                  label_of[ib], key, m.header, why);
                continue;
              }
              const auto& r = c->c;
              md += fmt::format(
                  "| {} | {} | {} | {} | {:+.1f}{} | [{:+.1f}, {:+.1f}] | {:.3g} | {} / {} | {} "
                  "({}) |\n",
                  label_of[ia], label_of[ib], key, m.header, 100 * r.diff, r.Outside() ? " ✱" : "",
                  100 * r.ci_low, 100 * r.ci_high, r.p_mcnemar, c->seeds_a, c->seeds_b, c->n,
                  c->floors);
              if (std::string(m.key) == "recall_1m" || std::string(m.key) == "success_1.0m" ||
                  std::string(m.key) == "success_0.2m" ||
                  std::string(m.key) == "success_1.0m_h10") {
                std::string verdict = r.ci_low > 0    ? "supported"
                                      : r.ci_high < 0 ? "contradicted"
                                                      : "not resolved";
                // One training run of a learned row: its training noise is not in the interval.
                if ((c->seeds_a < 2 && Seeded(rows_of[ia])) ||
                    (c->seeds_b < 2 && Seeded(rows_of[ib])))
                  verdict += " (one seed: training noise not in the interval)";
                claims_md += fmt::format(
                    "| {} | {} | {} | {} | {} | {:+.1f} | [{:+.1f}, {:+.1f}] | {:.3g} | {} / {} | "
                    "{} ({}) | {} |\n",
                    name, key, label_of[ia], label_of[ib], m.header, 100 * r.diff, 100 * r.ci_low,
                    100 * r.ci_high, r.p_mcnemar, c->seeds_a, c->seeds_b, c->n, c->floors, verdict);
              }
              comparisons_csv +=
                  fmt::format("{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g}\n", name, key, m.key,
                              Csv(label_of[ia]), Csv(label_of[ib]), 100 * r.diff, 100 * r.ci_low,
                              100 * r.ci_high, r.p_mcnemar);
            }
          }
        }
      }
      WriteFileAtomic(out + "/" + name + ".md", md);
      WriteFileAtomic(out + "/" + name + ".csv", csv);
      spdlog::info("tables: {}/{}.md and .csv", out, name);
    }
    WriteFileAtomic(out + "/comparisons.csv", comparisons_csv);
    WriteFileAtomic(out + "/comparisons.md", claims_md);
    for (const auto& m : mixed) spdlog::warn("tables: {}", m);
    if (!missing.empty()) {
      for (const auto& m : missing) spdlog::warn("tables: no result for {}", m);
      if (a->strict)
        throw Error(fmt::format("tables: {} results are missing (see above)", missing.size()));
    }
    if (a->strict && !mixed.empty())
      throw Error(
          fmt::format("tables --strict: {} (re-run its evaluations with one build)", mixed[0]));
    return 0;
  };
}

}  // namespace

Runner AddTablesCommand(CLI::App& app) { return AddTables(app); }

}  // namespace floc::cli
