#include "floc/cli/common.h"

#include <filesystem>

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

}  // namespace floc::cli
