#pragma once
// The output and config flags of the commands that evaluate a trained model (eval, track,
// pfnet-eval): --out (results JSON), --table (a Markdown row), --json, --cache (DESDF cache),
// --set (config overrides) and --threads (train.threads).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "floc/cli/common.h"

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

}  // namespace floc::cli
