#pragma once
// The room style pre-training loop (paper stage 2) and the alternative pre-trainings of
// Table 6, from one YAML config (experiments/pretrain/*.yaml):
//   collect -> clean -> per epoch: embed all -> kNN under R = D - lambda M -> InfoMap ->
//   pseudo-labels + centroid memory -> train with L_C + gamma L_pred -> log.
// The alternatives train the same encoder with another loss (the clustering then only feeds the
// log): simclr (two augmented views, NT-Xent) and depth_align, a cross-modal pre-training in
// the spirit of 3DP: each image is aligned (InfoNCE) with the depth profile its camera sees,
// D planar column depths cast on the floorplan at the capture pose (the depth a sensor would
// give; the synthetic benchmark has no depth images), through a small MLP depth branch.
// Outputs in the run folder: encoder.pt (the trunk's state dict with torchvision names, what
// model.trunk_init of the observation models reads), style_net.pt, metrics.jsonl and
// metrics.csv (one row per epoch: the clustering made at its start, the losses during it),
// purity.png (purity and NMI per epoch), cleaning.png, config.yaml and summary.json.
#include <cstdint>
#include <string>

#include "floc/models/resnet.h"
#include "floc/train/dist_options.h"
#include "pretrain/cleaning.h"
#include "pretrain/clustering.h"
#include "pretrain/collection.h"
#include "pretrain/constraints.h"

namespace floc {
class ConfigNode;
}

namespace floc::pretrain {

// depth_align's targets: <maps>/<scene>/map.png at resolution_m_per_px, f_w from
// <episodes>/camera.yaml unless given.
struct DepthAlignOptions {
  std::string maps;
  double resolution_m_per_px = 0.01;
  int columns = 32;
  double max_range_m = 15.0;
  double f_w = 0.0;  // 0: from <episodes>/camera.yaml (required there then)
  int hidden = 256;
};

struct PretrainOptions {
  std::string method = "room_style";  // room_style (the paper) | simclr | depth_align
  CollectionOptions data;
  double holdout_fraction = 0.1;  // capture positions kept out of training (E_s accuracy)
  int width = 64, height = 64;    // network input (images are resized)
  CleaningOptions cleaning;
  models::ResNetOptions trunk{18, {false, false, false}, 4, false};
  std::string init;  // optional trunk weights (torchvision names), e.g. ImageNet
  std::string init_prefix;
  // Refinement: lambda fixed (>= 0; 0 = no refinement) or learnable (FitLambda, starting at
  // lambda_init, re-fitted every epoch and used at the next clustering).
  bool lambda_learnable = true;
  double lambda = 0.5, max_lambda = 1.0;
  KnnOptions knn;
  ClusterOptions clustering;
  double tau = 0.05, momentum = 0.2, gamma = 1.0;
  int pairs_per_batch = 64;
  int style_hidden = 256;
  int projection_dim = 128;  // simclr, depth_align: projection head output
  DepthAlignOptions depth;
  double lr = 3.5e-4, weight_decay = 5e-4;
  int epochs = 20, batch_size = 64, instances_per_cluster = 4,
      steps_per_epoch = 0;  // 0: clustered images / batch
  int embed_batch = 128;
  double min_crop_scale = 0.6;  // augmentation: random resized crop
  bool flip = true;
  double color_jitter = 0.0;  // brightness / contrast jitter (simclr uses 0.4)
  int threads = 0;
  uint64_t seed = 0;
};
PretrainOptions LoadPretrainOptions(const ConfigNode& node);

struct PretrainSummary {
  int images = 0, dropped = 0, epochs = 0;
  double final_purity = 0, final_nmi = 0, seconds = 0, lambda = 0;
  int final_clusters = 0;
};

// Data parallel with dist.world_size > 1 (train.batch_size is per rank; see the loop for what
// is shared): one clustering for all ranks (embeddings gathered, rank 0's labels broadcast).
PretrainSummary Pretrain(const PretrainOptions& options, const std::string& run_dir,
                         const std::string& resolved_yaml, const train::DistOptions& dist = {});

}  // namespace floc::pretrain
