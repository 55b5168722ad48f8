#include "floc/cli/dist_flags.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "floc/core/error.h"

namespace floc::cli {

void AddDistFlags(CLI::App& app, DistFlags* f) {
  app.add_option("--rank", f->rank, "This process's rank (default: $RANK, else 0)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--world-size", f->world_size,
                 "Number of processes (default: $WORLD_SIZE, else 1)")
      ->check(CLI::PositiveNumber);
  app.add_option("--master-addr", f->master_addr,
                 "Rank 0's address (default: $MASTER_ADDR, else 127.0.0.1)");
  app.add_option("--master-port", f->master_port,
                 "Rank 0's store port (default: $MASTER_PORT, else 29500)")
      ->check(CLI::Range(1, 65535));
}

dist::DistOptions ResolveDist(const DistFlags& f) {
  dist::DistOptions d = dist::DistOptionsFromEnv();
  if (f.world_size > 0) d.world_size = f.world_size;
  if (f.rank >= 0) d.rank = f.rank;
  if (!f.master_addr.empty()) d.master_addr = f.master_addr;
  if (f.master_port > 0) d.master_port = f.master_port;
  if (d.rank >= d.world_size)
    throw Error(fmt::format("--rank {} must be below --world-size {}", d.rank, d.world_size));
  if (d.world_size > 1) spdlog::set_pattern(fmt::format("[%H:%M:%S] [rank {}] %^%l%$ %v", d.rank));
  return d;
}

}  // namespace floc::cli
