#pragma once
// One observation model behind one interface: the single-frame net (mono), the multi-view net
// (mv), the learned selection between them (comp, F3Loc_f) and the hard-threshold selector
// (hard), built from YAML, predicting per-column depths of the reference view.
#include <torch/torch.h>

#include <string>

#include "floc/models/depth_nets.h"
#include "floc/models/state_dict.h"

namespace floc {
class ConfigNode;
}

namespace floc::models {

// The observation model variants (YAML model.type: mono | mv | comp | hard).
enum class ModelType { kMono, kMv, kComp, kHard };
const char* ModelTypeName(ModelType type);

struct ModelOptions {
  ModelType type = ModelType::kMono;
  MonoNetOptions mono;
  MvNetOptions mv;
  int selector_channels = 64;
  double hard_threshold = 0.005;  // hard: mono when the variance of the L+1 positions is below
  int source_frames = 3;          // L
  std::string mono_checkpoint, mv_checkpoint;  // comp / hard: trained branches (frozen)
  std::string trunk_init;         // optional: weights for the trunk(s) (torchvision names)
  std::string trunk_init_prefix;  // key prefix inside that file ("" for a torchvision state dict)
  // optional: a trained trunk loaded over trunk_init, layer by layer as far as it goes (3DP_m:
  // conv1..layer2 from 3DP_s's best.pt, layer3-4 from the pre-trained encoder)
  std::string trunk_overlay, trunk_overlay_prefix;
  double loss_shape_weight = 1.0;  // L1 + w (1 - cosine)
};
// A `trunk` section ({depth, dilate, last_layer}) over the given defaults.
ResNetOptions LoadResNetOptions(const ConfigNode& node, ResNetOptions defaults);
// f_w: the dataset camera's focal / width (the multi-view geometry needs it).
ModelOptions LoadModelOptions(const ConfigNode& node, double f_w);

struct ModelOutput {
  torch::Tensor depth;  // [B, fW]
  torch::Tensor prob;   // [B, fW, D]
  // comp / hard only: the selection weights (w_mv, w_mono) [B, 2] and each branch's depth at the
  // multi-view columns [B, fW] (the mono branch's from its probabilities as they are fused).
  torch::Tensor weights, mv_depth, mono_depth;
};

class ObservationModelImpl : public torch::nn::Module {
 public:
  explicit ObservationModelImpl(const ModelOptions& options);
  // ref_img [B,3,H,W]; src_img [B,L,3,H,W] and poses are used by mv / comp / hard.
  ModelOutput forward(const torch::Tensor& ref_img, const torch::Tensor& src_img,
                      const torch::Tensor& ref_pose, const torch::Tensor& src_pose,
                      const torch::Tensor& ref_mask = {}, const torch::Tensor& src_mask = {});
  // Output columns for an image width (the trunk's output stride).
  int OutputColumns(int image_width) const;
  // A one-line description stored in checkpoints; a checkpoint of another architecture is refused.
  std::string Architecture() const;
  // What the optimizer trains: everything, or only the selector for comp.
  std::vector<torch::Tensor> TrainableParameters();
  // Loads the trunk initialization (trunk_init) into every trunk; returns a report per trunk.
  // partial: the weights may stop at an earlier layer than a trunk (layerK the last under
  // `prefix`): that trunk's layers after K keep what they have; the ones before are all loaded.
  std::vector<StateDictReport> InitTrunks(const TensorDict& weights, const std::string& prefix,
                                          bool partial = false);
  const ModelOptions& options() const { return options_; }
  bool uses_sources() const { return options_.type != ModelType::kMono; }

  MonoDepthNet mono{nullptr};
  MvDepthNet mv{nullptr};
  Selector selector{nullptr};

 private:
  ModelOptions options_;
  torch::Tensor d_vals_;
};
TORCH_MODULE(ObservationModel);

// Checkpoints: one torch.save-compatible dict ("model.<name>" tensors, "optimizer" bytes,
// "meta.*"), written atomically.
struct Checkpoint {
  TensorDict model;
  std::string optimizer;  // serialized torch::optim state ("" when absent)
  std::string architecture;
  int64_t epoch = -1;
  double best_metric = -1;
  std::string torch_rng;
  double seconds = 0;  // the run's wall seconds up to this checkpoint (a resume adds to them)
};
void SaveCheckpoint(const std::string& path, const Checkpoint& c);
Checkpoint LoadCheckpoint(const std::string& path);
// Loads a checkpoint's weights into the model, refusing another architecture or missing keys.
void LoadModelWeights(ObservationModelImpl& model, const std::string& path);
// comp / hard: fills the mono and mv branches from options().mono_checkpoint / mv_checkpoint
// (runs of the single-frame and multi-view configs).
void LoadBranchCheckpoints(ObservationModelImpl& model);

}  // namespace floc::models
