#pragma once
// The pre-training loop (paper stage 2) for every method of method_registry.cpp, from one YAML
// config (experiments/pretrain/*.yaml):
//   collect -> clean -> per epoch: embed all -> kNN under R = D - lambda M -> InfoMap ->
//   the method's epoch (its sampler, loss and heads) -> log.
// The room style method (the paper) trains on the clustering; the alternatives of Table 6
// train the same encoder with another loss, and the clustering then only feeds the log.
// Outputs in the run folder: encoder.pt (the trunk's state dict with torchvision names, what
// model.trunk_init of the observation models reads), the method's files (room_style:
// style_net.pt), metrics.jsonl and metrics.csv (one row per epoch, the same columns: the
// clustering made at its start, the losses during it, the method's columns), purity.png
// (purity and NMI per epoch), cleaning.png, config.yaml and summary.json.
#include <string>

#include "floc/dist/dist_options.h"
#include "pretrain/pretrain_options.h"

namespace floc::pretrain {

struct PretrainSummary {
  int images = 0, dropped = 0, epochs = 0;
  double final_purity = 0, final_nmi = 0, seconds = 0, lambda = 0;
  int final_clusters = 0;
};

// Data parallel with dist.world_size > 1 (train.batch_size is per rank; see the loop for what
// is shared): one clustering for all ranks (embeddings gathered, rank 0's labels broadcast).
PretrainSummary Pretrain(const PretrainOptions& options, const std::string& run_dir,
                         const std::string& resolved_yaml, const dist::DistOptions& dist = {});

}  // namespace floc::pretrain
