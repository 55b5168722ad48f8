#pragma once
// Helpers shared by subcommands.
#include <nlohmann/json.hpp>
#include <string>

#include "floc/core/config.h"

namespace floc::cli {

// The config file when given, else an empty map (all defaults).
ConfigNode LoadConfigOrDefaults(const std::string& path);
// Default DESDF cache for a dataset folder: runs/cache/desdf/<set name>-<hash of its path>.
std::string DefaultDesdfCache(const std::string& set_dir);
// Writes JSON atomically with a trailing newline.
void WriteJson(const std::string& path, const nlohmann::json& j);

}  // namespace floc::cli
