#pragma once
// The data-parallel flags of the training commands (train, pretrain). Apart from common.h
// because they resolve through floc::dist, which links LibTorch: only the floc-torch
// executable has them (floc/cli/CMakeLists.txt).
#include <string>

#include "floc/dist/dist_options.h"

namespace CLI {
class App;
}  // namespace CLI

namespace floc::cli {

// Data-parallel flags (--rank, --world-size, --master-addr, --master-port); unset flags take
// the launcher environment (RANK, WORLD_SIZE, MASTER_ADDR, MASTER_PORT).
struct DistFlags {
  int rank = -1, world_size = -1, master_port = -1;
  std::string master_addr;
};
void AddDistFlags(CLI::App& app, DistFlags* flags);
// Also tags this process's log lines with its rank when there are several.
dist::DistOptions ResolveDist(const DistFlags& flags);

}  // namespace floc::cli
