#pragma once
// The validation-loss rule of every learned row (observation models, PF-net, LASER): an epoch
// improves when its loss is below the best so far by more than a relative min_delta; a run stops
// after `patience` epochs without improvement, and it has converged when its last
// max(1, patience) epochs did not improve. Torch-free.
#include <algorithm>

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
};

}  // namespace floc
