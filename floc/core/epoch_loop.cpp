#include "floc/core/epoch_loop.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>

#include "floc/core/error.h"
#include "floc/core/stopwatch.h"

namespace floc {

bool RunRecord::RecordEpoch(int epoch, double val_loss, std::optional<double> metric,
                            double min_delta) {
  const bool loss_improved = plateau.Record(epoch, val_loss, min_delta);
  const bool improved = metric ? (best_epoch < 0 || *metric > best_metric) : loss_improved;
  if (improved) {
    best_metric = metric ? *metric : -val_loss;
    best_epoch = epoch;
  }
  last_val_loss = val_loss;
  return improved;
}

RunSummary RunEpochs(const EpochLoopOptions& o, RunRecord r, const EpochHooks& hooks,
                     const RunLog* log) {
  FLOC_CHECK(hooks.run && hooks.save, "RunEpochs: both hooks are needed");
  const double before = r.seconds;
  auto wall = [&] { return before + SecondsSince(o.started); };
  auto should_stop = [&] {
    return r.plateau.epochs >= o.min_epochs && r.plateau.ShouldStop(o.patience);
  };
  // A resumed run that had stopped early stays stopped.
  bool stopped = r.plateau.epochs > 0 && should_stop();
  for (int epoch = r.plateau.epochs; epoch < o.epochs && !stopped; ++epoch) {
    const EpochOutcome e = hooks.run(epoch);
    r.items += e.items;
    r.train_seconds += e.train_seconds;
    r.last_train_loss = e.train_loss;
    const bool improved = r.RecordEpoch(epoch, e.val_loss, e.metric, o.min_delta);
    r.seconds = wall();
    hooks.save(epoch, improved, r);
    if (o.main_rank) {
      if (log != nullptr) log->Append(e.row);
      spdlog::info("{} epoch {} of {}: {}{}", o.tag, epoch, o.epochs, e.text,
                   improved ? " (best)" : "");
    }
    stopped = should_stop();
    if (stopped && o.main_rank)
      spdlog::info(
          "{}: val loss has not improved for {} epochs (best {:.4f} at epoch {}); stopping", o.tag,
          o.patience, r.plateau.best, r.plateau.best_epoch);
  }
  RunSummary s;
  s.epochs_run = r.plateau.epochs;
  s.best_epoch = r.best_epoch;
  s.best_metric = r.best_metric;
  s.best_metric_name = o.best_metric_name;
  s.best_val_loss = r.plateau.best;
  s.best_val_loss_epoch = r.plateau.best_epoch;
  s.converged = r.plateau.Converged(o.patience);
  s.convergence = r.plateau.ConvergenceText(o.patience, r.last_val_loss);
  s.stopped_early = stopped && r.plateau.epochs < o.epochs;
  s.last_train_loss = r.last_train_loss;
  s.last_val_loss = r.last_val_loss;
  s.seconds = wall();
  s.items_per_second = r.items / std::max(r.train_seconds, 1e-9);
  return s;
}

nlohmann::json RunSummaryJson(const RunSummary& s, const std::string& rate_key) {
  nlohmann::json j = {{"epochs_run", s.epochs_run},
                      {"best_epoch", s.best_epoch},
                      {"best_metric", s.best_metric},
                      {"best_metric_name", s.best_metric_name},
                      {"best_val_loss", s.best_val_loss},
                      {"best_val_loss_epoch", s.best_val_loss_epoch},
                      {"converged", s.converged},
                      {"stopped_early", s.stopped_early},
                      {"last_train_loss", s.last_train_loss},
                      {"last_val_loss", s.last_val_loss},
                      {"seconds", s.seconds},
                      {rate_key, s.items_per_second}};
  for (const auto& [k, v] : s.extra.items()) j[k] = v;
  return j;
}

std::string RunSummaryLine(const RunSummary& s, const std::string& unit,
                           const std::string& out_dir) {
  const std::string best = s.best_metric_name == "-val_loss"
                               ? fmt::format("best val loss {:.4f}", -s.best_metric)
                           : s.best_metric_name == "val_recall_1m"
                               ? fmt::format("best val recall@1m {:.1f} %", 100 * s.best_metric)
                               : fmt::format("best {} {:.4g}", s.best_metric_name, s.best_metric);
  return fmt::format(
      "{} epochs in {:.1f} s ({:.1f} {}/s); {} at epoch {} (from 0) -> {}/best.pt; {}",
      s.epochs_run, s.seconds, s.items_per_second, unit, best, s.best_epoch, out_dir,
      s.convergence);
}

}  // namespace floc
