#include "floc/core/provenance.h"

#include <fmt/format.h>

#include <fstream>
#include <thread>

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

std::string MachineDescription() {
  static const std::string description = [] {
    std::string model = "unknown CPU", line;
    std::ifstream in("/proc/cpuinfo");
    while (std::getline(in, line)) {
      if (line.rfind("model name", 0) != 0) continue;
      const size_t colon = line.find(':');
      if (colon == std::string::npos) break;
      // the text after ": ", runs of blanks as one space
      std::string m;
      for (char c : line.substr(colon + 1)) {
        if (c == '\t') c = ' ';
        if (c == ' ' && (m.empty() || m.back() == ' ')) continue;
        m += c;
      }
      while (!m.empty() && m.back() == ' ') m.pop_back();
      if (!m.empty()) model = m;
      break;
    }
    return fmt::format("{}, {} cores, {}", model, std::thread::hardware_concurrency(),
                       __builtin_cpu_supports("avx512f") ? "AVX-512" : "no AVX-512");
  }();
  return description;
}

nlohmann::json ProvenanceJson(const std::string& yaml) {
  nlohmann::json j = {{"git_commit", BuildCommit()}, {"machine", MachineDescription()}};
  if (!yaml.empty()) j["config_hash"] = ConfigHash(yaml);
  return j;
}

void SetCommandConfig(const std::string& yaml) { CommandConfig() = yaml; }

nlohmann::json CommandProvenance() { return ProvenanceJson(CommandConfig()); }

}  // namespace floc
