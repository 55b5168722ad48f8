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
// The CPU's family and model numbers as /proc/cpuinfo gives them ("family 25 model 17"; "" where
// it gives none). Machines of one model name can differ in speed and rounding (two "AMD EPYC, 2
// cores, AVX-512" of other models ran the same training steps 1.5-2.1x apart), so results name
// the model too.
std::string CpuSignature();
// The CPU: "<model name> (<signature>), <n> cores, AVX-512" or "..., no AVX-512" (reproduce.sh's
// stages.tsv writes the same string; older results in the archive have it without the signature).
std::string MachineDescription();
// {"git_commit": ..., "config_hash": ..., "machine": ...}; the hash is left out for an empty
// config.
nlohmann::json ProvenanceJson(const std::string& resolved_yaml);

}  // namespace floc
