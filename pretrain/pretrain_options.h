#pragma once
// The options every pre-training shares (data, images, cleaning, encoder, graph, clustering,
// optimizer, schedule), as the YAML sections of experiments/pretrain/*.yaml, plus the chosen
// method and its own section (method_registry.h: `room_style: {...}`, `simclr: {...}`, ...).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "floc/models/resnet.h"
#include "pretrain/cleaning.h"
#include "pretrain/clustering.h"
#include "pretrain/collection.h"
#include "pretrain/constraints.h"

namespace floc {
class ConfigNode;
}

namespace floc::pretrain {

class MethodSpec;

// Batched augmentation of the training images (image_bank.h Augment).
struct AugmentOptions {
  double min_crop_scale = 0.6;  // random resized crop, square, scale in [min, 1]
  bool flip = true;             // horizontal flip with probability 1/2
  double color_jitter = 0.0;    // brightness / contrast jitter (simclr uses 0.4)
};

struct PretrainOptions {
  std::string method = "room_style";       // a name of PretrainMethods() (method_registry.h)
  std::shared_ptr<const MethodSpec> spec;  // the method's own section, parsed
  CollectionOptions data;
  double holdout_fraction = 0.1;  // capture positions kept out of training (E_s accuracy)
  int width = 64, height = 64;    // network input (images are resized)
  AugmentOptions augment;
  CleaningOptions cleaning;
  models::ResNetOptions trunk{18, {false, false, false}, 4, false};
  std::string init;  // optional trunk weights (torchvision names), e.g. ImageNet
  std::string init_prefix;
  KnnOptions knn;  // knn.lambda is the method's (PretrainMethod::ClusteringLambda)
  ClusterOptions clustering;
  double lr = 3.5e-4, weight_decay = 5e-4;
  int epochs = 20, batch_size = 64,
      steps_per_epoch = 0;  // 0: the method's epoch pool / global batch
  int embed_batch = 128;
  int threads = 0;
  uint64_t seed = 0;
  // After these epochs (1-based, ascending, at most `epochs`) the encoder is also kept as
  // encoder_e<N>.pt: the probe of a pre-training against its length reads them.
  std::vector<int> snapshot_epochs;
};
// Reads the shared sections and the method's section; refuses the section of a method that is
// not the chosen one, so that no key is silently ignored.
PretrainOptions LoadPretrainOptions(const ConfigNode& node);

}  // namespace floc::pretrain
