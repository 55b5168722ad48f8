#pragma once
// Where a result came from: the build's git commit (compiled in by cmake/build_info.cmake), a
// hash of the resolved config that produced it and the machine it ran on. Every result and
// summary JSON carries them under "provenance", so a table can tell rows of different commits or
// configs apart, and a reader can tell why a re-made number moved (LibTorch rounds differently
// with and without AVX-512, and a training carries that far).
#include <nlohmann/json.hpp>
#include <string>

namespace floc {

// The commit floc was built from ("<12 hex>", "<12 hex>-dirty" or "unknown").
const char* BuildCommit();
// FNV-1a 64 of the resolved config text, as 16 hex digits.
std::string ConfigHash(const std::string& resolved_yaml);
// The CPU: "<model name>, <n> cores, AVX-512" or "..., no AVX-512" (reproduce.sh's stages.tsv
// writes the same string).
std::string MachineDescription();
// {"git_commit": ..., "config_hash": ..., "machine": ...}; the hash is left out for an empty
// config.
nlohmann::json ProvenanceJson(const std::string& resolved_yaml);
// The resolved config of this process's command (set where a command loads its config), and
// its provenance.
void SetCommandConfig(const std::string& resolved_yaml);
nlohmann::json CommandProvenance();

}  // namespace floc
