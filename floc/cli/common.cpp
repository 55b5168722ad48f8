#include "floc/cli/common.h"

#include <filesystem>
#include <iostream>

#include "floc/core/file_io.h"

namespace floc::cli {
namespace fs = std::filesystem;

ConfigNode LoadConfigOrDefaults(const std::string& path) {
  return path.empty() ? ConfigNode() : ConfigNode::LoadFile(path);
}

std::string DefaultDesdfCache(const std::string& set_dir) {
  const std::string abs = fs::weakly_canonical(fs::absolute(set_dir)).string();
  const std::string name = fs::path(abs).filename().string();
  return "runs/cache/desdf/" + name + "-" + HexU64(Fnv1a64(abs.data(), abs.size())).substr(0, 8);
}

void WriteJson(const std::string& path, const nlohmann::json& j) {
  WriteFileAtomic(path, j.dump(2) + "\n");
}

void EmitResults(const std::string& json_path, const std::string& table_path, bool print_json, const nlohmann::json& j,
                 const std::string& table) {
  if (!json_path.empty()) WriteJson(json_path, j);
  if (!table_path.empty()) WriteFileAtomic(table_path, table);
  if (print_json) {
    std::cout << j.dump(2) << std::endl;
  } else {
    std::cout << table;
  }
}

}  // namespace floc::cli
