#pragma once
// Helpers shared by subcommands.
#include <algorithm>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "floc/core/config.h"
#include "floc/train/dist_options.h"

namespace CLI {
class App;
}

namespace floc::cli {

// The config file when given, else an empty map (all defaults).
ConfigNode LoadConfigOrDefaults(const std::string& path);
// Default DESDF cache for a dataset folder: runs/cache/desdf/<set name>-<hash of its path>.
std::string DefaultDesdfCache(const std::string& set_dir);
// Writes JSON atomically with a trailing newline.
void WriteJson(const std::string& path, const nlohmann::json& j);
// Results of an evaluation: JSON to json_path and the Markdown table to table_path (each when
// not empty), and on stdout the JSON (print_json) or the table.
void EmitResults(const std::string& json_path, const std::string& table_path, bool print_json,
                 const nlohmann::json& j, const std::string& table);

// Data-parallel flags (--rank, --world-size, --master-addr, --master-port); unset flags take
// the launcher environment (RANK, WORLD_SIZE, MASTER_ADDR, MASTER_PORT).
struct DistFlags {
  int rank = -1, world_size = -1, master_port = -1;
  std::string master_addr;
};
void AddDistFlags(CLI::App& app, DistFlags* flags);
// Also tags this process's log lines with its rank when there are several.
train::DistOptions ResolveDist(const DistFlags& flags);

// --figure-steps of track / track-oracle: the filter updates after which the tracking figure
// gets a row (default 1, 10, 20).
std::shared_ptr<std::vector<int>> AddFigureStepsFlag(CLI::App& app);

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
