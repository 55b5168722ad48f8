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
// it gives none). Machines of one model name can differ in speed and rounding: on 2026-12-21 two
// "AMD EPYC, 2 cores, AVX-512" ran the same training steps 1.5-2.1x apart, and the pre-training
// fingerprint test needed a file for the second (family 25 model 17).
std::string CpuSignature();
// The CPU: "<model name> (<signature>), <n> cores, AVX-512" or "..., no AVX-512" (reproduce.sh's
// stages.tsv writes the same string; results up to 2026-12-21 have it without the signature).
std::string MachineDescription();
// {"git_commit": ..., "config_hash": ..., "machine": ...}; the hash is left out for an empty
// config.
nlohmann::json ProvenanceJson(const std::string& resolved_yaml);
// The resolved config of this process's command (set where a command loads its config), and
// its provenance.
void SetCommandConfig(const std::string& resolved_yaml);
nlohmann::json CommandProvenance();

}  // namespace floc
