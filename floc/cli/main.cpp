// The floc executables: thin subcommands that parse flags, load configs and call libraries.
// One main, two executables: floc (no LibTorch) and floc-torch (every command). floc hands a
// LibTorch command's command line to floc-torch unchanged.
// Errors are one clear line on stderr and a non-zero exit: 1 for bad input (floc::Error: the
// line names the file, line or key), 2 for an internal error (a bug: a failed FLOC_CHECK, or an
// exception that no floc code turned into a message).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstring>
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

// The commands. Those that need LibTorch are linked into floc-torch only (commands.h); the
// floc executable, which does not link LibTorch, hands them over to floc-torch, so that the
// commands that need none (synth, the oracles, tables, plan, config-hash, ...) start in a
// fraction of the 0.4-0.5 s of CPU that loading LibTorch costs every process.
struct Command {
  const char* name;
  const char* help;
  floc::cli::Runner (*add)(CLI::App&);  // null where not linked: the command runs in floc-torch
};
const Command kCommands[] = {
    {"desdf", "Compute (or load from cache) the DESDF of a map.png", floc::cli::AddDesdfCommand},
    {"eval-oracle", "Single-frame localization from ground-truth depths over a split",
     floc::cli::AddEvalOracleCommand},
    {"track-oracle", "Histogram-filter tracking from ground-truth depths and odometry",
     floc::cli::AddTrackOracleCommand},
    {"info", "Describe a dataset folder (Gibson layout)", floc::cli::AddInfoCommand},
    {"bench-core", "Time the CPU core: DESDF, likelihood, motion update",
     floc::cli::AddBenchCoreCommand},
    {"train", "Train an observation model (mono / mv / comp) from a YAML config",
     floc::cli::AddTrainCommand},
    {"eval", "Observation evaluation of a trained model on a split", floc::cli::AddEvalCommand},
    {"track", "Histogram-filter tracking with a trained model along trajectories",
     floc::cli::AddTrackCommand},
    {"room-classifier",
     "Image room-type classifier from the map's room labels, for the room prior's classifier "
     "source",
     floc::cli::AddRoomClassifierCommand},
    {"bench-models", "Forward latency and training throughput of the observation networks",
     floc::cli::AddBenchModelsCommand},
    {"pretrain",
     "Room style pre-training (or SimCLR, depth alignment) of the trunk encoder from a YAML config",
     floc::cli::AddPretrainCommand},
    {"bench-cluster", "Time the pre-training clustering step (kNN + InfoMap) and its peak memory",
     floc::cli::AddBenchClusterCommand},
    {"tables", "Write the paper's tables (Markdown + CSV) from a run folder's results",
     floc::cli::AddTablesCommand},
    {"plan", "Compose the reproduction's run configs (experiments/runs.yaml) for a preset",
     floc::cli::AddPlanCommand},
    {"config-hash",
     "Print the hash of a config as resolved (the provenance.config_hash of results)",
     floc::cli::AddConfigHashCommand},
    {"machine",
     "Print the machine as results record it (provenance.machine, stages.tsv): CPU, its family and "
     "model, cores, AVX-512",
     floc::cli::AddMachineCommand},
    {"figure-history", "Figure 3: tracking recall vs accuracy threshold per history length",
     floc::cli::AddFigureHistoryCommand},
    {"figure-curves",
     "Training curves (val and train loss per epoch, seeds overlaid) of learned run folders",
     floc::cli::AddFigureCurvesCommand},
    {"figure-compare", "PNG images side by side under labels (e.g. F3Loc beside Ours)",
     floc::cli::AddFigureCompareCommand},
    {"figure-bands", "Lines with interval bands from a CSV (x, series, mean, low, high)",
     floc::cli::AddFigureBandsCommand},
    {"pfnet-train", "Train the PF-net baseline (re-implemented) end to end on 4-view chunks",
     floc::cli::AddPfNetTrainCommand},
    {"pfnet-eval", "Evaluate a PF-net checkpoint as a localizer (global initialization)",
     floc::cli::AddPfNetEvalCommand},
    {"laser-train", "Train the LASER baseline (re-implemented) on single views of the floors",
     floc::cli::AddLaserTrainCommand},
    {"laser-eval", "Evaluate a LASER checkpoint as a single-frame localizer (grid + refinement)",
     floc::cli::AddLaserEvalCommand},
    {"laser-track", "Track trajectories with LASER's score volumes in the histogram filter",
     floc::cli::AddLaserTrackCommand},
    {"synth", "Synthetic indoor benchmark: layouts, rendering, datasets, previews",
     floc::cli::AddSynthCommand},
    {"builtin-data", "Write the small built-in benchmark (Gibson layout) to a folder",
     floc::cli::AddBuiltinDataCommand},
};

// The command a command line names: its first word that is not a flag (the top level has only
// flags without values: -v, --help), or nullptr.
const Command* NamedCommand(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (argv[i][0] == '-') continue;
    for (const Command& c : kCommands)
      if (c.name == std::string(argv[i])) return &c;
    return nullptr;
  }
  return nullptr;
}

// Runs the command line in the LibTorch commands' executable, the file beside this one named
// as this one with "-torch" appended (floc -> floc-torch; a copy floc-x -> floc-x-torch).
// Returns only when it could not be started.
int HandOverToTorch(char** argv, const Command& c) {
  std::error_code ec;
  fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) self = fs::absolute(argv[0], ec);
  const fs::path exe = self.parent_path() / (self.filename().string() + "-torch");
  execv(exe.c_str(), argv);
  spdlog::error(
      "floc {}: this command needs LibTorch and runs in {}, which could not be "
      "started: {} (it is built with floc; a copy of floc needs its -torch beside it)",
      c.name, exe.string(), std::strerror(errno));
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  auto logger = spdlog::stderr_color_mt("floc");
  spdlog::set_default_logger(logger);
  spdlog::set_pattern("[%H:%M:%S] %^%l%$ %v");
  if (const Command* c = NamedCommand(argc, argv); c != nullptr && c->add == nullptr)
    return HandOverToTorch(argv, *c);
  if (!floc::RetainFreedMemory()) spdlog::warn("glibc refused the allocator settings (mallopt)");

  CLI::App app{"floc: visual floorplan localization (F3Loc + room style knowledge)"};
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "Debug logging");
  std::map<CLI::App*, floc::cli::Runner> runners;
  for (const Command& c : kCommands) {
    CLI::App* sub = app.add_subcommand(c.name, c.help);
    if (c.add != nullptr) runners[sub] = c.add(*sub);
  }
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
