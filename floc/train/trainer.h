#pragma once
// The training loop for observation models: Adam with weight decay and an epoch schedule,
// deterministic data order and augmentation from the seed, validation every epoch (loss and
// localization recall), atomic checkpoints (last.pt, best.pt) with optimizer state, resumable,
// and metrics.jsonl / metrics.csv beside the resolved config in the run folder.
#include <string>

#include "floc/core/epoch_loop.h"
#include "floc/data/torch_dataset.h"
#include "floc/dist/dist_options.h"
#include "floc/eval/oracle.h"
#include "floc/models/observation_model.h"
#include "floc/models/precision.h"

namespace floc {
class ConfigNode;
}

namespace floc::train {

struct TrainOptions {
  std::string method;   // the name in result tables (default from the model type: F3Loc_s, ...)
  std::string dataset;  // set folder in the chunks layout
  std::string train_split = "train", val_split = "val";
  double resolution_m_per_px = 0.01;
  data::ImageOptions images;
  models::ModelOptions model;
  int epochs = 10;
  int batch_size = 8;
  double lr = 1e-3, weight_decay = 0.0;
  enum class LrSchedule {
    kConstant,
    kStep,
    kCosine
  };  // optim.lr_schedule: constant | step | cosine
  LrSchedule lr_schedule = LrSchedule::kConstant;
  double lr_gamma = 0.5;  // step: factor every lr_step_epochs
  int lr_step_epochs = 5;
  int threads = 0;       // intra-op threads (0: all cores)
  int data_threads = 2;  // image decoding threads
  uint64_t seed = 0;
  int log_every = 20;                              // steps between log lines
  int max_train_samples = 0, max_val_samples = 0;  // 0: all
  // dataset.train_floor_fraction / train_repeat: fine-tune on the first part of the training
  // floors, each sample `train_repeat` times an epoch (label efficiency; data::ChunkSampling).
  double train_floor_fraction = 1.0;
  int train_repeat = 1;
  // dataset.train_views: every labelled view of a chunk is a training sample (single-frame
  // models, the default for mono), or only the reference view (multi-view and fusion models,
  // which need the source views before it). Validation always uses the reference view.
  bool train_every_view = false;
  // Early stopping on the validation loss: stop after `patience` epochs without an improvement
  // larger than min_delta (relative); 0: run every epoch.
  int patience = 0;
  int min_epochs = 0;  // no early stop before this many epochs (e.g. until the lr has dropped)
  double min_delta = 0.0;
  bool val_recall = true;       // localization recall on val each epoch
  int max_steps_per_epoch = 0;  // 0: the whole epoch (tests cut epochs short)
  bool freeze_batchnorm =
      false;  // BatchNorm layers keep their statistics (eval mode) while training
  // The encoder probe: the single-frame model's trunk keeps its initialization (no gradient,
  // eval mode); only the rest (attention, depth head) trains.
  bool freeze_trunk = false;
  // train.precision: fp32, or bf16 (mixed precision: the forward's convolutions and matrix
  // products in bfloat16 under CPU autocast, weights, gradients and optimizer in float32; see
  // floc/models/precision.h). Validation and evaluation run in float32 either way.
  models::Precision precision = models::Precision::kFp32;
  eval::OracleOptions localization;  // DESDF, rays, likelihood for the recall
};
// Reads `dataset`, `images`, `model`, `optim`, `train` sections (see experiments/models/).
TrainOptions LoadTrainOptions(const ConfigNode& node);

// Trains into run_dir (created); the summary's best metric is the validation recall at 1 m (or
// -val_loss without train.val_recall), its items training images, its extra the precision.
// With resume, continues from run_dir/last.pt: the data order,
// augmentation and optimizer state make the result equal to an uninterrupted run.
//
// Data parallel (dist.world_size > 1, see distributed.h): train.batch_size is per rank; each
// step takes one global batch of world x batch_size from the epoch's seeded order and rank r
// its r-th slice, so the samples seen equal one process with the global batch. Gradients are
// weighted by each rank's share of the global batch and summed (bucketed all-reduce), which
// equals that process's gradient. BatchNorm uses per-rank batch statistics (as PyTorch DDP
// without SyncBatchNorm; train.freeze_batchnorm keeps them fixed). Validation is sharded and
// its metrics all-reduced; only rank 0 writes checkpoints and logs.
RunSummary Train(const TrainOptions& options, const std::string& run_dir, bool resume,
                 const std::string& resolved_config_yaml, const dist::DistOptions& dist = {});

}  // namespace floc::train
