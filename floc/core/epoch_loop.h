#pragma once
// The epoch loop of every trainer (observation models, PF-net, LASER): the learning-rate-free
// skeleton they share. Each epoch the trainer's hook trains and validates; the loop records the
// validation loss (ValLossPlateau: early stopping and convergence) and the model-selection
// metric, lets the trainer write best.pt (when the epoch improved it) and last.pt, appends the
// metrics row, prints the epoch's line, and stops after `patience` epochs without improvement
// (not before min_epochs). A resumed run continues from the record its last.pt kept; a run that
// had stopped stays stopped. The summary it returns is the one type every trainer reports.
// Torch-free: checkpoints are the trainer's (its hook writes them).
#include <chrono>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "floc/core/plateau.h"
#include "floc/core/run_log.h"

namespace floc {

// What a run has done so far: restored from last.pt on a resume, handed to the save hook.
struct RunRecord {
  ValLossPlateau plateau;  // the validation loss: early stopping and convergence
  double best_metric = 0;  // best.pt's selection metric (higher is better)
  int best_epoch = -1;     // best.pt's epoch (0-based)
  double last_train_loss = 0, last_val_loss = 0;
  double items = 0;          // training items (images, chunks) seen
  double train_seconds = 0;  // seconds spent in training steps (not validation)
  double seconds = 0;        // the run's wall seconds up to the last checkpoint

  // Records epoch `epoch`'s validation loss (the plateau) and its selection metric (strictly
  // higher is better; without one, best.pt follows the plateau's improvements); returns whether
  // the epoch improved best.pt.
  bool RecordEpoch(int epoch, double val_loss, std::optional<double> metric, double min_delta);
};

// One epoch's figures, as the trainer's hook measured them.
struct EpochOutcome {
  double train_loss = 0, val_loss = 0;
  // Model selection: higher is better, strictly. Without it, best.pt follows the validation
  // loss (an epoch improves when the plateau rule, min_delta included, says so).
  std::optional<double> metric;
  double items = 0, train_seconds = 0;  // this epoch's training items and seconds
  nlohmann::json row;                   // the metrics row (the loop adds nothing to it)
  std::string text;                     // the epoch's figures for its log line
};

struct EpochLoopOptions {
  std::string tag;  // log prefix: "train", "pfnet", "laser"
  int epochs = 1, patience = 0, min_epochs = 0;
  double min_delta = 0;
  std::string best_metric_name = "-val_loss";  // how summary.json names the selection metric
  bool main_rank = true;  // only the main rank logs (other ranks of a data-parallel run)
  // When the trainer started: its set-up (data loading) counts in the run's seconds.
  std::chrono::steady_clock::time_point started = std::chrono::steady_clock::now();
};

struct EpochHooks {
  std::function<EpochOutcome(int epoch)> run;  // trains epoch `epoch` and validates
  // Writes best.pt when `improved`, and last.pt with `record` (the loop's state after the epoch,
  // its `seconds` the run's wall time so far). Called on every rank; ranks synchronize inside.
  std::function<void(int epoch, bool improved, const RunRecord& record)> save;
};

// What every trainer reports at the end (summary.json, the last log line).
struct RunSummary {
  int epochs_run = 0;
  int best_epoch = -1;  // best.pt's epoch, from 0
  double best_metric = 0;
  std::string best_metric_name = "-val_loss";
  double best_val_loss = 0;  // the lowest validation loss, at best_val_loss_epoch
  int best_val_loss_epoch = -1;
  bool converged = false, stopped_early = false;
  std::string convergence;  // ValLossPlateau::ConvergenceText
  double last_train_loss = 0, last_val_loss = 0, seconds = 0;
  double items_per_second = 0;                      // training items per second of training
  nlohmann::json extra = nlohmann::json::object();  // the trainer's own fields for summary.json
};

// Runs epochs record.plateau.epochs .. options.epochs - 1 (all of them for a fresh record).
// `log`: the metrics files (nullptr: none). record.seconds (a resumed run's wall time before this
// process) is added to the time the loop measures.
RunSummary RunEpochs(const EpochLoopOptions& options, RunRecord record, const EpochHooks& hooks,
                     const RunLog* log);

// summary.json of a run: its fields, the training rate under `rate_key`, then `extra`.
nlohmann::json RunSummaryJson(const RunSummary& s, const std::string& rate_key);
// The last line of a run's log: epochs, time, rate (`unit` per second), best.pt's epoch and
// metric, what the validation loss did.
std::string RunSummaryLine(const RunSummary& s, const std::string& unit,
                           const std::string& out_dir);

}  // namespace floc
