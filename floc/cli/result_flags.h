#pragma once
// The flags that the commands training a model or a learned localizer share (train,
// pfnet-train, laser-train), and those of the commands that evaluate one (eval, track,
// pfnet-eval, laser-eval, laser-track): --out (results JSON), --table (a Markdown row), --json,
// --cache (DESDF cache), --set (config overrides) and --threads (train.threads); and what the
// result JSON of a learned localizer carries, the training run's convergence with it.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "floc/cli/common.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/json_file.h"
#include "floc/data/dataset.h"
#include "floc/eval/oracle.h"
#include "floc/eval/report.h"

namespace floc::cli {

struct ResultFlags {
  std::string* out;
  std::string* table;
  bool* json;
  std::string* cache;
  std::vector<std::string>* set;
  ConfigFlags* flags;
};

// --config (what the checkpoint was trained with), --checkpoint (best.pt / last.pt of a run of
// `trainer`) and --split: what every baseline's evaluation command asks first. `what` names the
// config (e.g. "LASER").
inline void AddCheckpointFlags(CLI::App& app, const std::string& what, const std::string& trainer,
                               std::string* config, std::string* checkpoint, std::string* split) {
  app.add_option("--config", *config, what + " config the checkpoint was trained with")->required();
  app.add_option("--checkpoint", *checkpoint, "best.pt / last.pt of a " + trainer + " run")
      ->required();
  app.add_option("--split", *split, "train, val or test")
      ->check(CLI::IsMember({"train", "val", "test"}));
}

inline void AddResultFlags(CLI::App& app, const ResultFlags& f) {
  app.add_option("--out", *f.out, "Results JSON");
  app.add_option("--table", *f.table, "Markdown table row file");
  app.add_flag("--json", *f.json, "Print the JSON on stdout");
  app.add_option("--cache", *f.cache, "DESDF cache folder");
  app.add_option("--set", *f.set, "Override a config value (repeatable)");
  f.flags->Add(app, "--threads", "train.threads", "Threads (0: all cores)");
}

struct TrainFlags {
  std::string* config;
  std::string* out;
  bool* resume;
  std::vector<std::string>* set;
  ConfigFlags* flags;
};

// --config and --out (both required), --resume, --dataset (dataset.path), --set and --threads
// (train.threads) of a training command.
inline void AddTrainFlags(CLI::App& app, const TrainFlags& f, const std::string& config_help,
                          const std::string& dataset_help) {
  app.add_option("--config", *f.config, config_help)->required();
  app.add_option("--out", *f.out, "Run folder (checkpoints, metrics.jsonl/csv, config.yaml)")
      ->required();
  app.add_flag("--resume", *f.resume, "Continue the run in --out from its last.pt");
  f.flags->Add(app, "--dataset", "dataset.path", dataset_help);
  app.add_option("--set", *f.set, "Override a config value: --set train.epochs=3 (repeatable)");
  f.flags->Add(app, "--threads", "train.threads", "Intra-op threads (0: all cores)");
}

// The set a learned localizer's eval command localizes (chunks or single frames, not
// trajectories: `command` names the one refusing them, `hint` what to run instead), its layout
// written into `loc`.
inline data::FrameSet OpenLocalizerSet(const std::string& dataset, double resolution_m_per_px,
                                       const std::string& command, const std::string& hint,
                                       eval::OracleOptions* loc) {
  data::FrameSet set = data::FrameSet::Open(dataset, "auto", 3, resolution_m_per_px);
  if (set.layout() == data::SetLayout::kTrajectory)
    throw Error(fmt::format("{}: {} localizes chunks or single frames, not trajectories{}", dataset,
                            command, hint.empty() ? "" : " (" + hint + ")"));
  loc->layout = data::LayoutName(set.layout());
  loc->source_frames = set.source_frames();
  return set;
}

// The training run's convergence, for the tables: converged, epochs_run, best_epoch and learned
// (whether the model beat its no-image level, where the trainer says so: PF-net) from the
// summary.json beside `checkpoint`, where there is one.
inline void AddTrainingSummary(const std::string& checkpoint, nlohmann::json* j) {
  if (checkpoint.empty()) return;
  const std::string summary =
      std::filesystem::path(checkpoint).parent_path().string() + "/summary.json";
  if (!FileExists(summary)) return;
  const nlohmann::json s = ReadJsonFile(summary);
  for (const char* k : {"converged", "epochs_run", "best_epoch", "learned"}) {
    if (s.contains(k)) (*j)[k] = s[k];
  }
}

// The result JSON of a learned localizer's eval command: the metrics, the method's label, the
// localizer, the views per estimate, the training run's convergence (AddTrainingSummary), the
// localizer's counters, the set and the split.
inline nlohmann::json LocalizerResultJson(const eval::ObservationResult& r,
                                          const std::string& method, const std::string& localizer,
                                          int views, const std::string& checkpoint,
                                          const std::string& dataset, const std::string& split) {
  nlohmann::json j = eval::ObservationJson(r);
  j["method"] = method;
  j["localizer"] = localizer;
  j["views"] = views;
  AddTrainingSummary(checkpoint, &j);
  for (const auto& [k, v] : r.localizer_stats) j[k] = v;
  j["dataset"] = dataset;
  j["split"] = split;
  return j;
}

}  // namespace floc::cli
