#include "floc/cli/common.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <thread>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/provenance.h"

namespace floc::cli {

std::shared_ptr<std::vector<int>> AddFigureStepsFlag(CLI::App& app) {
  auto steps = std::make_shared<std::vector<int>>(std::vector<int>{1, 10, 20});
  app.add_option("--figure-steps", *steps,
                 "Filter updates after which the figure gets a row (default 1 10 20)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  return steps;
}

namespace fs = std::filesystem;

ConfigNode LoadConfigOrDefaults(const std::string& path) {
  return path.empty() ? ConfigNode() : ConfigNode::LoadFile(path);
}

CLI::Option* ConfigFlags::Add(CLI::App& app, const std::string& flag, const std::string& key,
                              const std::string& help) {
  flags_.push_back({flag, key, "", nullptr});
  Flag& f = flags_.back();
  f.option = app.add_option(flag, f.value, help + " (config key " + key + ")");
  return f.option;
}

std::vector<ConfigNode::Override> ConfigFlags::Given() const {
  std::vector<ConfigNode::Override> out;
  for (const Flag& f : flags_) {
    if (f.option->count() > 0) out.push_back({f.key + "=" + f.value, f.name});
  }
  return out;
}

RunConfig LoadRunConfig(const std::string& path, const std::vector<std::string>& sets,
                        const ConfigFlags& flags) {
  std::vector<ConfigNode::Override> overrides;
  for (const std::string& s : sets) overrides.push_back({s, "--set"});
  for (auto& f : flags.Given()) overrides.push_back(std::move(f));
  RunConfig rc{ConfigNode::Load(path, overrides), ""};
  rc.resolved_yaml = YAML::Dump(rc.node.node()) + "\n";
  return rc;
}

std::string DefaultDesdfCache(const std::string& set_dir) {
  const std::string abs = fs::weakly_canonical(fs::absolute(set_dir)).string();
  const std::string name = fs::path(abs).filename().string();
  return "runs/cache/desdf/" + name + "-" + HexU64(Fnv1a64(abs.data(), abs.size())).substr(0, 8);
}

namespace {
// The JSON with the provenance (commit, config hash, machine) of the config that ran added.
nlohmann::json WithProvenance(const nlohmann::json& j, const RunConfig& ran) {
  nlohmann::json out = j;
  if (out.is_object() && !out.contains("provenance"))
    out["provenance"] = ProvenanceJson(ran.resolved_yaml);
  return out;
}
}  // namespace

void WriteJson(const std::string& path, const nlohmann::json& j, const RunConfig& ran) {
  WriteFileAtomic(path, WithProvenance(j, ran).dump(2) + "\n");
}

void EmitResults(const std::string& json_path, const std::string& table_path, bool print_json,
                 const nlohmann::json& in, const std::string& table, const RunConfig& ran) {
  const nlohmann::json j = WithProvenance(in, ran);
  if (!json_path.empty()) WriteFileAtomic(json_path, j.dump(2) + "\n");
  if (!table_path.empty()) WriteFileAtomic(table_path, table);
  if (print_json) {
    std::cout << j.dump(2) << std::endl;
  } else {
    std::cout << table;
  }
}

CLI::Option* AddThreadsFlag(CLI::App& app, int* threads, const std::string& help) {
  const int hw = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  return app.add_option("--threads", *threads, help)
      ->check(CLI::Validator(
          [hw](std::string& value) -> std::string {
            int n = 0;
            if (!CLI::detail::lexical_cast(value, n)) return "not a whole number: " + value;
            if (n < 0) return fmt::format("{} is negative (0 means all cores)", n);
            if (n > hw) {
              return fmt::format("{} threads, but this machine has {} hardware threads", n, hw);
            }
            return std::string();
          },
          fmt::format("0..{}", hw)));
}

}  // namespace floc::cli
