#include "floc/core/provenance.h"

#include <fmt/format.h>

#include <fstream>
#include <thread>

#include "floc/core/file_io.h"

namespace floc {

std::string ConfigHash(const std::string& yaml) {
  return HexU64(Fnv1a64(yaml.data(), yaml.size()));
}

namespace {
// The value of the first /proc/cpuinfo line whose key is `key`, runs of blanks as one space (""
// when there is none).
std::string CpuInfoField(const std::string& key) {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) != 0) continue;
    const size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    // the whole key before the colon: "model" is also the start of "model name"
    std::string k = line.substr(0, colon);
    while (!k.empty() && (k.back() == ' ' || k.back() == '\t')) k.pop_back();
    if (k != key) continue;
    std::string v;
    for (char c : line.substr(colon + 1)) {
      if (c == '\t') c = ' ';
      if (c == ' ' && (v.empty() || v.back() == ' ')) continue;
      v += c;
    }
    while (!v.empty() && v.back() == ' ') v.pop_back();
    return v;
  }
  return "";
}
}  // namespace

std::string CpuSignature() {
  static const std::string signature = [] {
    const std::string family = CpuInfoField("cpu family"), model = CpuInfoField("model");
    if (family.empty() || model.empty()) return std::string();
    return fmt::format("family {} model {}", family, model);
  }();
  return signature;
}

std::string MachineDescription() {
  static const std::string description = [] {
    std::string model = CpuInfoField("model name");
    if (model.empty()) model = "unknown CPU";
    const std::string signature = CpuSignature();
    if (!signature.empty()) model += " (" + signature + ")";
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

}  // namespace floc
