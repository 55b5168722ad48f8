#pragma once
// The validation-loss rule of every learned row (observation models, PF-net, LASER): an epoch
// improves when its loss is below the best so far by more than a relative min_delta; a run stops
// after `patience` epochs without improvement, and it has converged when its last
// max(1, patience) epochs did not improve. Torch-free.
#include <fmt/format.h>

#include <algorithm>
#include <string>

namespace floc {

struct ValLossPlateau {
  double best = 0;
  int best_epoch = -1;  // 0-based; -1 before the first epoch
  int epochs = 0;       // epochs recorded

  // Records epoch `epoch` (0-based, in order); returns whether it improved.
  bool Record(int epoch, double val_loss, double min_delta) {
    const bool improved = best_epoch < 0 || val_loss < best * (1.0 - min_delta);
    if (improved) {
      best = val_loss;
      best_epoch = epoch;
    }
    epochs = epoch + 1;
    return improved;
  }
  int EpochsWithoutImprovement() const { return epochs - 1 - best_epoch; }
  bool ShouldStop(int patience) const {
    return patience > 0 && EpochsWithoutImprovement() >= patience;
  }
  bool Converged(int patience) const {
    return best_epoch >= 0 && EpochsWithoutImprovement() >= std::max(1, patience);
  }
  // What happened, for a run's last log line (epochs counted from 0, as in summary.json and
  // metrics.csv): converged, still improving at the last epoch, or not improving for fewer
  // epochs than `patience` asks, split by whether the last loss is above the best (got worse)
  // or not (plateaued).
  std::string ConvergenceText(int patience, double last_val_loss) const {
    if (best_epoch < 0) return "NOT converged (no epoch ran)";
    const int stale = EpochsWithoutImprovement();
    if (Converged(patience)) {
      return fmt::format("converged (val loss not improving for {} epochs after epoch {})", stale,
                         best_epoch);
    }
    if (stale == 0) return "NOT converged (val loss still improving at the last epoch)";
    return fmt::format(
        "NOT converged (val loss {} after epoch {}: {:.4f} -> {:.4f} at the last epoch; {} "
        "epochs without improvement, patience {})",
        last_val_loss > best ? "got worse" : "plateaued", best_epoch, best, last_val_loss, stale,
        std::max(1, patience));
  }
};

}  // namespace floc
