// floc tables: the paper's tables as Markdown and CSV, the paper's reported numbers beside the
// measured ones, from experiments/tables.yaml and the result JSON files of a run folder (the
// work is floc/eval/tables.h; this parses the flags and writes the files).
#include <iostream>

#include "floc/cli/commands.h"
#include "floc/core/error.h"
#include "floc/core/log.h"
#include "floc/eval/tables.h"

namespace floc::cli {
namespace {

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
    const std::vector<eval::TableSpec> specs = eval::LoadTableSpecs(a->spec);
    if (a->list) {
      for (const auto& t : specs) std::cout << t.name << "\n";
      return 0;
    }
    if (!a->results.empty()) {
      const eval::TableSpec& t = eval::FindTable(specs, a->results, a->spec);
      for (const auto& path : eval::TableResultFiles(t, a->seeds)) std::cout << path << "\n";
      return 0;
    }
    if (a->run.empty()) throw Error("floc tables: --run is required (or --list, --results)");
    const std::string out = a->out.empty() ? a->run + "/tables" : a->out;
    const eval::TablesOutput t =
        eval::MakeTables(specs, eval::RunFolderReader(a->run), a->run, a->seeds);
    for (const auto& m : t.mixed) spdlog::warn("tables: {}", m);
    for (const auto& m : t.missing) spdlog::warn("tables: no result for {}", m);
    // --strict refuses before anything is written.
    if (a->strict && !t.missing.empty())
      throw Error(fmt::format("tables: {} results are missing (see above)", t.missing.size()));
    if (a->strict && !t.mixed.empty())
      throw Error(
          fmt::format("tables --strict: {} (re-run its evaluations with one build)", t.mixed[0]));
    eval::WriteTables(t, out);
    for (const auto& table : t.tables) spdlog::info("tables: {}/{}.md and .csv", out, table.name);
    return 0;
  };
}

}  // namespace

Runner AddTablesCommand(CLI::App& app) { return AddTables(app); }

}  // namespace floc::cli
