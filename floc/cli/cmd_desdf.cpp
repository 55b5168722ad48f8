#include <fmt/format.h>

#include <chrono>

#include "floc/cli/commands.h"
#include "floc/cli/common.h"
#include "floc/core/log.h"
#include "floc/geometry/desdf.h"

namespace floc::cli {

Runner AddDesdfCommand(CLI::App& app) {
  struct Args {
    std::string map, out, config;
    double resolution = 0.01;
    ConfigFlags flags;  // --threads
  };
  auto a = std::make_shared<Args>();
  app.add_option("--map", a->map, "map.png (255 free)")->required();
  app.add_option("--out", a->out, "Folder for desdf.npy + desdf.yaml (reused when up to date)")
      ->required();
  app.add_option("--resolution", a->resolution, "Map resolution, metres per pixel")
      ->check(CLI::PositiveNumber);
  app.add_option("--config", a->config,
                 "YAML with desdf options (orientations, cell_size_m, max_range_m, threads)");
  a->flags.Add(app, "--threads", "threads", "Threads (0: all cores)");
  return [a]() {
    const ConfigNode cfg = LoadRunConfig(a->config, {}, a->flags).node;
    const int threads = cfg.GetInt("threads", 0, 0, 4096);
    geometry::DesdfOptions opt = geometry::LoadDesdfOptions(cfg);
    opt.threads = threads;
    const auto fp = geometry::Floorplan::LoadPng(a->map, a->resolution);
    const auto t0 = std::chrono::steady_clock::now();
    bool recomputed = false;
    const auto d = geometry::LoadOrComputeDesdf(fp, opt, a->out, &recomputed);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    spdlog::info("desdf {} x {} x {} (l {}, t {}) {} in {:.2f} s -> {}", d.rows, d.cols,
                 d.orientations, d.l_px, d.t_px, recomputed ? "computed" : "loaded from cache", s,
                 a->out);
    return 0;
  };
}

}  // namespace floc::cli
