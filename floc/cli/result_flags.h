#pragma once
// The output and config flags of the commands that evaluate a trained model (eval, track,
// pfnet-eval): --out (results JSON), --table (a Markdown row), --json, --cache (DESDF cache),
// --set (config overrides) and --threads (train.threads); and the training run's convergence
// that their result JSON carries.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "floc/cli/common.h"
#include "floc/core/file_io.h"
#include "floc/core/json_file.h"

namespace floc::cli {

struct ResultFlags {
  std::string* out;
  std::string* table;
  bool* json;
  std::string* cache;
  std::vector<std::string>* set;
  ConfigFlags* flags;
};

inline void AddResultFlags(CLI::App& app, const ResultFlags& f) {
  app.add_option("--out", *f.out, "Results JSON");
  app.add_option("--table", *f.table, "Markdown table row file");
  app.add_flag("--json", *f.json, "Print the JSON on stdout");
  app.add_option("--cache", *f.cache, "DESDF cache folder");
  app.add_option("--set", *f.set, "Override a config value (repeatable)");
  f.flags->Add(app, "--threads", "train.threads", "Threads (0: all cores)");
}

// The training run's convergence, for the tables: converged, epochs_run and best_epoch from the
// summary.json beside `checkpoint`, where there is one.
inline void AddTrainingSummary(const std::string& checkpoint, nlohmann::json* j) {
  if (checkpoint.empty()) return;
  const std::string summary =
      std::filesystem::path(checkpoint).parent_path().string() + "/summary.json";
  if (!FileExists(summary)) return;
  const nlohmann::json s = ReadJsonFile(summary);
  for (const char* k : {"converged", "epochs_run", "best_epoch"}) {
    if (s.contains(k)) (*j)[k] = s[k];
  }
}

}  // namespace floc::cli
