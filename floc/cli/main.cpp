// The floc executable: thin subcommands that parse flags, load configs and call libraries.
// Errors are one clear line on stderr and a non-zero exit: 1 for bad input (floc::Error: the
// line names the file, line or key), 2 for an internal error (a bug: a failed FLOC_CHECK, or an
// exception that no floc code turned into a message).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "floc/cli/commands.h"
#include "floc/core/allocator.h"
#include "floc/core/config.h"
#include "floc/core/error.h"

namespace {

namespace fs = std::filesystem;

std::vector<std::string> SubcommandNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(s->get_name());
  return names;
}

// The message of a command-line error, naming the culprit: an unknown (sub)command with the
// closest known name, a missing subcommand with the choices, or CLI11's own message prefixed
// with the command it concerns.
std::string ParseErrorMessage(CLI::App& app, int argc, char** argv, const CLI::ParseError& e) {
  CLI::App* cur = &app;
  std::string path = "floc";
  for (int i = 1; i < argc && argv[i][0] != '-'; ++i) {
    const std::vector<std::string> names = SubcommandNames(*cur);
    if (names.empty()) break;
    CLI::App* sub = nullptr;
    for (CLI::App* s : cur->get_subcommands([](CLI::App*) { return true; }))
      if (s->get_name() == argv[i]) sub = s;
    if (sub == nullptr) {
      return fmt::format("{}: unknown command '{}'{}; the commands are: {}", path, argv[i],
                         floc::DidYouMean(argv[i], names), fmt::join(names, ", "));
    }
    cur = sub;
    path += std::string(" ") + argv[i];
  }
  const std::vector<std::string> names = SubcommandNames(*cur);
  if (!names.empty() && cur->get_subcommands().empty() && cur->get_require_subcommand_min() > 0)
    return fmt::format("{}: a command is required, one of: {}", path, fmt::join(names, ", "));
  return fmt::format("{}: {} (see {} --help)", path, e.what(), path);
}

// The deepest subcommand that was parsed (the one that runs).
CLI::App* Deepest(CLI::App* app) {
  for (CLI::App* s : app->get_subcommands()) return Deepest(s);
  return app;
}

bool HoldsCheckpoint(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_directory(p, ec)) return p.extension() == ".pt";
  for (auto it = fs::recursive_directory_iterator(p, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (it->path().extension() == ".pt") return true;
  }
  return false;
}

// The outputs a command names (--out, --out-dir) as they were before it ran, so that a failed
// command leaves nothing new there: a path it created is removed, and so are the entries it
// created inside a folder that existed. What holds a checkpoint (*.pt: a training interrupted
// after an epoch, which --resume continues) is kept and said so.
class OutputGuard {
 public:
  explicit OutputGuard(CLI::App* cmd) {
    for (const char* flag : {"--out", "--out-dir"}) {
      const CLI::Option* opt = cmd->get_option_no_throw(flag);
      if (opt == nullptr || opt->count() == 0) continue;
      Output o{fs::path(opt->as<std::string>()), false, {}};
      std::error_code ec;
      o.existed = fs::exists(o.path, ec);
      if (o.existed && fs::is_directory(o.path, ec)) {
        for (const auto& e : fs::directory_iterator(o.path, ec)) o.before.insert(e.path());
      }
      outputs_.push_back(std::move(o));
    }
  }
  void Clean() const {
    for (const Output& o : outputs_) {
      std::error_code ec;
      if (!o.existed) {
        Remove(o.path);
      } else if (fs::is_directory(o.path, ec)) {
        std::vector<fs::path> created;
        for (const auto& e : fs::directory_iterator(o.path, ec))
          if (!o.before.count(e.path())) created.push_back(e.path());
        for (const fs::path& p : created) Remove(p);
      }
    }
  }

 private:
  struct Output {
    fs::path path;
    bool existed;
    std::set<fs::path> before;
  };
  static void Remove(const fs::path& p) {
    std::error_code ec;
    if (!fs::exists(p, ec)) return;
    if (HoldsCheckpoint(p)) {
      spdlog::warn("kept {}: it holds a checkpoint (continue with --resume, or remove it)",
                   p.string());
      return;
    }
    fs::remove_all(p, ec);
    if (ec) {
      spdlog::warn("could not remove {}: {}", p.string(), ec.message());
    } else {
      spdlog::info("removed {}, written before the error", p.string());
    }
  }
  std::vector<Output> outputs_;
};

}  // namespace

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
  add("room-classifier",
      "Image room-type classifier from the map's room labels, for the room prior's classifier "
      "source",
      floc::cli::AddRoomClassifierCommand);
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
    // --help prints and exits 0; every other command-line error is bad input: exit 1.
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) return app.exit(e);
    spdlog::error("{}", ParseErrorMessage(app, argc, argv, e));
    return 1;
  }
  if (verbose) spdlog::set_level(spdlog::level::debug);
  const OutputGuard outputs(Deepest(&app));
  try {
    for (auto& [sub, run] : runners) {
      if (sub->parsed()) {
        const int rc = run();
        if (rc != 0) outputs.Clean();
        return rc;
      }
    }
  } catch (const floc::Error& e) {
    spdlog::error("{}", e.what());
    outputs.Clean();
    return 1;
  } catch (const std::exception& e) {  // floc::InternalError (FLOC_CHECK) and anything else
    spdlog::error("internal error (a bug in floc, please report it): {}", e.what());
    outputs.Clean();
    return 2;
  }
  return 1;
}
