// The floc executable: thin subcommands that parse flags, load configs and call libraries.
// Errors are one clear line on stderr and a non-zero exit: 1 for bad input (floc::Error: the
// line names the file, line or key), 2 for an internal error (a bug: a failed FLOC_CHECK, or an
// exception that no floc code turned into a message).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <map>

#include "floc/cli/commands.h"
#include "floc/core/allocator.h"
#include "floc/core/error.h"

int main(int argc, char** argv) {
  auto logger = spdlog::stderr_color_mt("floc");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");
  if (!floc::RetainFreedMemory()) spdlog::warn("glibc refused the allocator settings (mallopt)");

  CLI::App app{"floc: visual floorplan localization (F3Loc + room style knowledge)"};
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Debug logging");
  std::map<CLI::App*, floc::cli::Runner> runners;
  auto add = [&](const char* name, const char* help, floc::cli::Runner (*fn)(CLI::App&)) {
    CLI::App* sub = app.add_subcommand(name, help);
    runners[sub] = fn(*sub);
  };
  add("desdf", "Compute (or load from cache) the DESDF of a map.png", floc::cli::AddDesdfCommand);
  add("eval-oracle", "Single-frame localization from ground-truth depths over a split",
      floc::cli::AddEvalOracleCommand);
  add("track-oracle", "Histogram-filter tracking from ground-truth depths and odometry",
      floc::cli::AddTrackOracleCommand);
  add("info", "Describe a dataset folder (Gibson layout)", floc::cli::AddInfoCommand);
  add("bench-core", "Time the CPU core: DESDF, likelihood, motion update",
      floc::cli::AddBenchCoreCommand);
  add("train", "Train an observation model (mono / mv / comp) from a YAML config",
      floc::cli::AddTrainCommand);
  add("eval", "Observation evaluation of a trained model on a split", floc::cli::AddEvalCommand);
  add("track", "Histogram-filter tracking with a trained model along trajectories",
      floc::cli::AddTrackCommand);
  add("bench-models", "Forward latency and training throughput of the observation networks",
      floc::cli::AddBenchModelsCommand);
  add("pretrain",
      "Room style pre-training (or SimCLR, depth alignment) of the trunk encoder from a YAML "
      "config",
      floc::cli::AddPretrainCommand);
  add("bench-cluster", "Time the pre-training clustering step (kNN + InfoMap) and its peak memory",
      floc::cli::AddBenchClusterCommand);
  add("tables", "Write the paper's tables (Markdown + CSV) from a run folder's results",
      floc::cli::AddTablesCommand);
  add("plan", "Compose the reproduction's run configs (experiments/runs.yaml) for a preset",
      floc::cli::AddPlanCommand);
  add("config-hash",
      "Print the hash of a config as resolved (the provenance.config_hash of results)",
      floc::cli::AddConfigHashCommand);
  add("machine",
      "Print the machine as results record it (provenance.machine, stages.tsv): CPU, its family "
      "and model, cores, AVX-512",
      floc::cli::AddMachineCommand);
  add("figure-history", "Figure 3: tracking recall vs accuracy threshold per history length",
      floc::cli::AddFigureHistoryCommand);
  add("figure-curves",
      "Training curves (val and train loss per epoch, seeds overlaid) of learned run folders",
      floc::cli::AddFigureCurvesCommand);
  add("figure-compare", "PNG images side by side under labels (e.g. F3Loc beside Ours)",
      floc::cli::AddFigureCompareCommand);
  add("figure-bands", "Lines with interval bands from a CSV (x, series, mean, low, high)",
      floc::cli::AddFigureBandsCommand);
  add("pfnet-train", "Train the PF-net baseline (re-implemented) end to end on 4-view chunks",
      floc::cli::AddPfNetTrainCommand);
  add("pfnet-eval", "Evaluate a PF-net checkpoint as a localizer (global initialization)",
      floc::cli::AddPfNetEvalCommand);
  add("laser-train", "Train the LASER baseline (re-implemented) on single views of the floors",
      floc::cli::AddLaserTrainCommand);
  add("laser-eval", "Evaluate a LASER checkpoint as a single-frame localizer (grid + refinement)",
      floc::cli::AddLaserEvalCommand);
  add("laser-track", "Track trajectories with LASER's score volumes in the histogram filter",
      floc::cli::AddLaserTrackCommand);
  add("synth", "Synthetic indoor benchmark: layouts, rendering, datasets, previews",
      floc::cli::AddSynthCommand);
  add("builtin-data", "Write the small built-in benchmark (Gibson layout) to a folder",
      floc::cli::AddBuiltinDataCommand);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (verbose) spdlog::set_level(spdlog::level::debug);
  try {
    for (auto& [sub, run] : runners) {
      if (sub->parsed()) return run();
    }
  } catch (const floc::Error& e) {
    spdlog::error("{}", e.what());
    return 1;
  } catch (const std::exception& e) {  // floc::InternalError (FLOC_CHECK) and anything else
    spdlog::error("internal error (a bug in floc, please report it): {}", e.what());
    return 2;
  }
  return 1;
}
