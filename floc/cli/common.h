#pragma once
// Helpers shared by subcommands.
#include <algorithm>
#include <chrono>
#include <deque>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "floc/core/config.h"

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace floc::cli {

// The config file when given, else an empty map (all defaults).
ConfigNode LoadConfigOrDefaults(const std::string& path);

// Flags that stand for config keys (--threads -> train.threads). Each one given on the command
// line becomes the override "key=value", so the loaders' type and range checks apply to flags
// as to the file, and their messages name the flag.
class ConfigFlags {
 public:
  // Adds `flag` to `app`; when given, its value (parsed as YAML) sets the dotted `key`.
  CLI::Option* Add(CLI::App& app, const std::string& flag, const std::string& key,
                   const std::string& help);
  // The overrides of the flags that were given, in the order they were added.
  std::vector<ConfigNode::Override> Given() const;

 private:
  struct Flag {
    std::string name, key, value;
    CLI::Option* option = nullptr;
  };
  std::deque<Flag> flags_;  // a deque: CLI11 binds to the addresses of the values
};

// A subcommand's configuration, by the one path from flags to config: the file (or the
// defaults), then each --set, then each config flag that was given (flags win), loaded once.
struct RunConfig {
  ConfigNode node;
  std::string resolved_yaml;  // exactly what runs: file, base, --set and flags merged
};
RunConfig LoadRunConfig(const std::string& path, const std::vector<std::string>& sets,
                        const ConfigFlags& flags);
// A command's config as it ran and the options its loader made of it, loaded once: the result's
// provenance and the command read the same config.
template <typename Options>
struct Resolved {
  RunConfig config;
  Options options;
};
template <typename Options, typename Load>
Resolved<Options> Resolve(const std::string& path, const std::vector<std::string>& sets,
                          const ConfigFlags& flags, Load load) {
  RunConfig rc = LoadRunConfig(path, sets, flags);
  Options o = load(rc.node);
  return {std::move(rc), std::move(o)};
}
// Default DESDF cache for a dataset folder: runs/cache/desdf/<set name>-<hash of its path>.
std::string DefaultDesdfCache(const std::string& set_dir);
// Writes JSON atomically with a trailing newline, with the provenance of the config that ran
// (commit, hash of `ran.resolved_yaml`, machine) added as "provenance".
void WriteJson(const std::string& path, const nlohmann::json& j, const RunConfig& ran);
// Results of an evaluation: JSON (with the provenance of `ran`) to json_path and the Markdown
// table to table_path (each when not empty), and on stdout the JSON (print_json) or the table.
void EmitResults(const std::string& json_path, const std::string& table_path, bool print_json,
                 const nlohmann::json& j, const std::string& table, const RunConfig& ran);

// --figure-steps of track / track-oracle: the filter updates after which the tracking figure
// gets a row (default 1, 10, 20).
std::shared_ptr<std::vector<int>> AddFigureStepsFlag(CLI::App& app);

// A --threads flag: 0 (all cores) up to the hardware threads of this machine (a larger count
// on the command line is a typo or a flag copied from a bigger machine: refused, naming both).
// Config files keep `threads` up to 4096, as they travel between machines.
CLI::Option* AddThreadsFlag(CLI::App& app, int* threads, const std::string& help);

// Median wall time of `repeats` calls, in milliseconds.
template <typename F>
double MedianMs(int repeats, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto a = std::chrono::steady_clock::now();
    f();
    t.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

}  // namespace floc::cli
