#include "floc/core/provenance.h"

#include "floc/core/file_io.h"

namespace floc {

namespace {
std::string& CommandConfig() {
  static std::string config;
  return config;
}
}  // namespace

std::string ConfigHash(const std::string& yaml) {
  return HexU64(Fnv1a64(yaml.data(), yaml.size()));
}

nlohmann::json ProvenanceJson(const std::string& yaml) {
  nlohmann::json j = {{"git_commit", BuildCommit()}};
  if (!yaml.empty()) j["config_hash"] = ConfigHash(yaml);
  return j;
}

void SetCommandConfig(const std::string& yaml) { CommandConfig() = yaml; }

nlohmann::json CommandProvenance() { return ProvenanceJson(CommandConfig()); }

}  // namespace floc
