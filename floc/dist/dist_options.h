#pragma once
// Where a process sits in a data-parallel run (torch-free, for the command line).
#include <string>

namespace floc::dist {

struct DistOptions {
  int rank = 0, world_size = 1;
  std::string master_addr = "127.0.0.1";
  int master_port = 29500;
  double timeout_s = 45;  // a collective that waits longer fails
};
// The launcher environment (RANK, WORLD_SIZE, MASTER_ADDR, MASTER_PORT, FLOC_DIST_TIMEOUT_S)
// over the defaults; malformed values throw naming the variable.
DistOptions DistOptionsFromEnv();

}  // namespace floc::dist
