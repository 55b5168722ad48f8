#pragma once
// F3Loc's observation networks: the single-frame net (depth_net), the multi-view net
// (mv_depth_net with its cost filter) and the selection network with probability fusion
// (comp_d_net). Module and parameter names follow F3Loc, so its checkpoints load by name.
#include <torch/torch.h>

#include "floc/models/blocks.h"
#include "floc/models/resnet.h"

namespace floc {
class ConfigNode;
}

namespace floc::models {

struct DepthRange {
  double d_min = 0.1, d_max = 15.0, d_hyp = -0.2;
  int64_t num_hypotheses = 128;  // D
};

struct MonoNetOptions {
  ResNetOptions trunk{50, {false, false, true}, 4, false};  // output stride 16
  int feature_channels = 128;  // conv after the trunk; also the attention width (= D in F3Loc)
  DepthRange depth;
  bool position_code_quirk = true;  // reproduce F3Loc's (fW, fH) flattening of the 2-D code
};

struct MvNetOptions {
  ResNetOptions trunk{50, {false, false, false}, 1, false};  // output stride 4
  // 3DP's multi-view trunk (BoLeiChen/FLoc mv_depth_net.py): after the ResNet, 2 x 2 stride-2
  // transposed convolutions with these output channels (BN + ReLU between them), each halving
  // the output stride; empty: F3Loc's net. 3DP: layer4 (stride 16), then [512, 256].
  std::vector<int> upsample;
  int feature_channels = 64;  // C
  DepthRange depth;
  double f_w = 3.0 / 8.0;
};

// Single-frame head after the trunk (depth_feature_res minus its resnet).
class MonoHeadImpl : public torch::nn::Module {
 public:
  MonoHeadImpl(int in_channels, int channels, bool quirk);
  // feat [N, Cin, fH, fW], mask [N, H, W] (nonzero = valid) or undefined.
  // Returns {logits [N, fW, channels], attention [N, fW, fH*fW]}.
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& feat,
                                                  const torch::Tensor& mask);
  ConvBnReLU conv{nullptr};
  torch::nn::Sequential pos_mlp_2d{nullptr}, pos_mlp_1d{nullptr};
  torch::nn::Linear q_proj{nullptr}, k_proj{nullptr}, v_proj{nullptr};

 private:
  bool quirk_;
};
TORCH_MODULE(MonoHead);

// depth_feature_res: resnet ("resnet.0.*" as F3Loc's Sequential(IntermediateLayerGetter)) + head.
class MonoFeatureImpl : public torch::nn::Module {
 public:
  explicit MonoFeatureImpl(const MonoNetOptions& o);
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& image,
                                                  const torch::Tensor& mask);
  torch::nn::Sequential resnet{nullptr};
  ResNet trunk{nullptr};  // the same module as resnet[0]
  MonoHead head{nullptr};
};
TORCH_MODULE(MonoFeature);

struct DepthPrediction {
  torch::Tensor depth;  // [N, fW] metres
  torch::Tensor prob;   // [N, fW, D]
  torch::Tensor attn;
};

// depth_net: state-dict keys "depth_feature.resnet.0.*", "depth_feature.conv.*", ...
class MonoDepthNetImpl : public torch::nn::Module {
 public:
  explicit MonoDepthNetImpl(const MonoNetOptions& o);
  DepthPrediction forward(const torch::Tensor& image, const torch::Tensor& mask = {});
  // From trunk features (skips the ResNet), for tests and cached features.
  DepthPrediction ForwardFeatures(const torch::Tensor& feat, const torch::Tensor& mask = {});
  MonoFeature depth_feature{nullptr};
  const MonoNetOptions& options() const { return options_; }

 private:
  DepthPrediction Finish(const torch::Tensor& logits, const torch::Tensor& attn);
  MonoNetOptions options_;
  torch::Tensor d_vals_;
};
TORCH_MODULE(MonoDepthNet);

// Multi-view column features after the trunk (mv_depth_feature_res minus its resnet).
class MvHeadImpl : public torch::nn::Module {
 public:
  MvHeadImpl(int in_channels, int channels);
  // feat [B, Cin, fH, fW], mask [B, H, W] or undefined -> {[B, fW, C], attention [B, fW, fH]}.
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& feat,
                                                  const torch::Tensor& mask);
  ConvBnReLU conv{nullptr};
  torch::nn::Sequential pos_mlp_1d{nullptr};
  torch::nn::Linear q_proj{nullptr}, k_proj{nullptr}, v_proj{nullptr};

 private:
  int channels_;
};
TORCH_MODULE(MvHead);

class MvFeatureImpl : public torch::nn::Module {
 public:
  explicit MvFeatureImpl(const MvNetOptions& o);
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& image,
                                                  const torch::Tensor& mask);
  // The trunk's features: resnet, then the upsampling where there is one.
  torch::Tensor Features(const torch::Tensor& image);
  ResNet resnet{nullptr};                   // "resnet.*" as F3Loc's IntermediateLayerGetter
  torch::nn::Sequential upsample{nullptr};  // MvNetOptions::upsample (3DP), or none
  MvHead head{nullptr};
};
TORCH_MODULE(MvFeature);

// U-Net over (fW, D) of the variance cost volume (cost_filer).
class CostFilterImpl : public torch::nn::Module {
 public:
  explicit CostFilterImpl(int channels);
  // [N, C, fW, D] -> [N, 1, fW, D]; fW and D need not be multiples of 8 (padded inside).
  torch::Tensor forward(const torch::Tensor& volume);
  ConvBnReLU cbr1{nullptr};
  torch::nn::Sequential down1{nullptr}, down2{nullptr}, down3{nullptr};
  ConvTransBnReLU up1{nullptr}, up2{nullptr}, up3{nullptr};
  torch::nn::Conv2d conv{nullptr};
};
TORCH_MODULE(CostFilter);

// Every intermediate of the multi-view net, for tests and inspection.
struct MvIntermediates {
  torch::Tensor column_feat;    // [N, L+1, C, fW]
  torch::Tensor feat_vol;       // [N, L+1, C, fW, D] (only with keep_volumes)
  torch::Tensor valid_vol;      // [N, L+1, fW, D] bool (only with keep_volumes)
  torch::Tensor cost_vol;       // [N, C, fW, D]
  torch::Tensor cost_filtered;  // [N, fW, D]
  DepthPrediction out;
};

class MvDepthNetImpl : public torch::nn::Module {
 public:
  explicit MvDepthNetImpl(const MvNetOptions& o);
  // ref_img [N, 3, H, W], src_img [N, L, 3, H, W], poses [N, 3] / [N, L, 3] (x, y, yaw; metres).
  DepthPrediction forward(const torch::Tensor& ref_img, const torch::Tensor& src_img,
                          const torch::Tensor& ref_pose, const torch::Tensor& src_pose,
                          const torch::Tensor& ref_mask = {}, const torch::Tensor& src_mask = {});
  // From trunk features of ref then sources per sample: feats [N * (L+1), Cin, fH, fW].
  MvIntermediates ForwardFeatures(const torch::Tensor& feats, const torch::Tensor& ref_pose,
                                  const torch::Tensor& src_pose, const torch::Tensor& masks = {},
                                  bool keep_volumes = false);
  MvFeature depth_feature{nullptr};
  CostFilter cost_filter{nullptr};
  const MvNetOptions& options() const { return options_; }

 private:
  MvNetOptions options_;
  torch::Tensor d_vals_;
};
TORCH_MODULE(MvDepthNet);

// Reference-frame points (column w, depth d) seen from each source frame: [N, L, W, D] columns.
torch::Tensor ProjectToSources(const torch::Tensor& ref_pose, const torch::Tensor& src_pose,
                               const torch::Tensor& d_vals, int64_t width, double f_w);
// Column features [B, C, W] read at normalized column positions g [B, W, D] (-1 and 1 the outer
// edges of the first and last column) by linear interpolation, zero outside: what F3Loc's
// grid_sample (bilinear, zero padding, align_corners false) computes on the one-pixel-wide
// feature map, as a batch of products with a sparse interpolation matrix. The positions take no
// gradient (they come from the poses). [B, C, W, D]
torch::Tensor SampleColumns(const torch::Tensor& feat, const torch::Tensor& g);
// get_rel_pose: sources relative to the reference, yaw wrapped to [-pi, pi). [N, L, 3]
torch::Tensor RelativePoses(const torch::Tensor& ref_pose, const torch::Tensor& src_pose);

// The selection MLP (F3Loc's selector with use_pred): 3 L + 2 -> C -> C -> 2, softmax.
class SelectorImpl : public torch::nn::Module {
 public:
  SelectorImpl(int L, int channels);
  // rel_pose [N, L, 3], d_pair [N, 2] (mean mv depth, mean mono depth) -> [N, 2] (w_mv, w_mono).
  torch::Tensor forward(const torch::Tensor& rel_pose, const torch::Tensor& d_pair);
  torch::nn::Sequential mlp{nullptr};

 private:
  int L_;
};
TORCH_MODULE(Selector);

struct FusedPrediction {
  torch::Tensor weights;            // [N, 2]
  torch::Tensor prob_mono_resized;  // [N, 1, fW, D]
  torch::Tensor prob;               // [N, fW, D]
  torch::Tensor depth;              // [N, fW]
};
// prob = w_mv prob_mv + w_mono resize(prob_mono) (bilinear to the multi-view width).
FusedPrediction FuseProbabilities(const torch::Tensor& weights, const torch::Tensor& prob_mv,
                                  const torch::Tensor& prob_mono, const torch::Tensor& d_vals);

// L1 + w_shape (1 - mean cosine similarity) between predicted and ground-truth depth vectors.
struct DepthLoss {
  torch::Tensor l1, shape, total;
};
DepthLoss ComputeDepthLoss(const torch::Tensor& pred, const torch::Tensor& gt, double shape_weight);

}  // namespace floc::models
