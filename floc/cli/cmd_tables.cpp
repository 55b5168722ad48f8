// floc tables: the paper's tables as Markdown and CSV, the paper's reported numbers beside the
// measured ones, from experiments/tables.yaml and the result JSON files of a run folder.
#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "floc/cli/commands.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/log.h"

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
  static const std::vector<Metric> tracking = {{"R@0.2 m", "success_0.2m", true},
                                               {"R@1 m", "success_1.0m", true},
                                               {"RMSE(S) m", "rmse_s_m", false},
                                               {"RMSE(A) m", "rmse_a_m", false}};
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

// The result file (relative to the run folder) a row reads for the column group `set`.
std::string ResultPath(const YAML::Node& row, const std::string& set) {
  return Replace(row["result"].as<std::string>(), "{set}", set);
}

YAML::Node Need(const YAML::Node& n, const std::string& key, const std::string& where) {
  if (!n[key]) throw Error(fmt::format("{}: missing key '{}'", where, key));
  return n[key];
}

Runner AddTables(CLI::App& app) {
  struct Args {
    std::string spec = "experiments/tables.yaml", run, out;
    bool strict = false, list = false;
    std::string results;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--spec", a->spec, "Table layout and paper numbers");
  app.add_option("--run", a->run, "Run folder holding eval/*.json (runs/<preset>)");
  app.add_option("--out", a->out, "Output folder (default <run>/tables)");
  app.add_flag("--strict", a->strict, "Fail when a row that should have a result has none");
  app.add_flag("--list", a->list,
               "Print the spec's table names, one per line (the one list the scripts read)");
  app.add_option("--results", a->results,
                 "Print the result files the rows of this table read, one per line, {set} "
                 "expanded (what scripts/reproduce.sh produces)");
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
      for (const auto& row : Need(table, "rows", where)) {
        if (!row["result"]) continue;
        for (const auto& set : Need(table, "sets", where)) {
          const std::string path = ResultPath(row, set.first.as<std::string>());
          if (std::find(printed.begin(), printed.end(), path) != printed.end()) continue;
          printed.push_back(path);
          std::cout << path << "\n";
        }
      }
      return 0;
    }
    if (a->run.empty()) throw Error("floc tables: --run is required (or --list, --results)");
    const std::string out = a->out.empty() ? a->run + "/tables" : a->out;
    MakeDirs(out);
    std::vector<std::string> missing;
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
      std::string md = fmt::format(
          "# {}\n\nFor each metric: the paper's number (on the dataset named below) and the one "
          "measured here. Recall in %, RMSE in m. Generated by `floc tables` from {}.\n\n",
          Need(table, "title", where).as<std::string>(), a->run);
      for (const auto& [key, label] : sets) md += fmt::format("- `{}`: {}\n", key, label);
      md += "\n";
      std::string head = "| Method |", rule = "|---|";
      for (const auto& [key, label] : sets) {
        for (const auto& m : metrics) {
          head += fmt::format(" {} {} paper | {} {} measured |", key, m.header, key, m.header);
          rule += "---:|---:|";
        }
      }
      md += head + "\n" + rule + "\n";
      std::string csv = "table,method,set,metric,paper,measured,note\n";
      for (const auto& row : Need(table, "rows", where)) {
        const std::string method = Need(row, "method", where).as<std::string>();
        std::string line = "| " + method + " |";
        bool not_converged = false;
        for (const auto& [key, label] : sets) {
          const YAML::Node paper = row["paper"] ? row["paper"][key] : YAML::Node();
          nlohmann::json result;
          std::string note;
          if (row["result"]) {
            const std::string rel = ResultPath(row, key), path = a->run + "/" + rel;
            if (FileExists(path)) {
              result = nlohmann::json::parse(ReadFile(path));
              not_converged = not_converged ||
                              (result.contains("converged") && !result["converged"].get<bool>());
            } else {
              note = fmt::format("not run ({} missing)", rel);
              missing.push_back(fmt::format("{} / {} / {}: {}", name, method, key, path));
            }
          } else {
            note = row["note"] ? row["note"].as<std::string>() : "not implemented";
          }
          for (size_t k = 0; k < metrics.size(); ++k) {
            const Metric& m = metrics[k];
            const std::string p =
                paper && paper.IsSequence() && k < paper.size() ? Paper(paper[k], m.percent) : "-";
            std::string v = note;
            if (note.empty() && m.optional && !result.contains(m.key)) {
              v = "-";
            } else if (note.empty()) {
              if (!result.contains(m.key))
                throw Error(
                    fmt::format("{}: result for '{}' has no key '{}'", where, method, m.key));
              v = result[m.key].is_null() ? "n/a (no success)"
                                          : Num(result[m.key].get<double>(), m.percent);
            }
            line += fmt::format(" {} | {} |", p, v);
            csv += fmt::format("{},{},{},{},{},{},{}\n", name, Csv(method), key, Csv(m.header), p,
                               note.empty() ? v : "", Csv(note));
          }
        }
        // A model whose val loss still improved at its last epoch is marked where it is read.
        if (not_converged) line.insert(2 + method.size(), " (not converged)");
        md += line + "\n";
      }
      WriteFileAtomic(out + "/" + name + ".md", md);
      WriteFileAtomic(out + "/" + name + ".csv", csv);
      spdlog::info("tables: {}/{}.md and .csv", out, name);
    }
    if (!missing.empty()) {
      for (const auto& m : missing) spdlog::warn("tables: no result for {}", m);
      if (a->strict)
        throw Error(fmt::format("tables: {} rows have no result (see above)", missing.size()));
    }
    return 0;
  };
}

}  // namespace

Runner AddTablesCommand(CLI::App& app) { return AddTables(app); }

}  // namespace floc::cli
