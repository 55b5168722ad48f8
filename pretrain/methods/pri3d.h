#pragma once
// 3DP as its paper describes it (Chen et al., ACM MM 2025), built as Pri3D (Hou et al., ICCV
// 2021), whose two objectives 3DP's abstract names; 3DP's own pre-training code was never
// released (../shared/docs/BASELINES.md, section 5). On pairs of captures of one floor that see
// the same surfaces:
//   - view invariance: dense features (the encoder's trunk + a light FPN decoder to stride 4)
//     of pixels that see the same point in both views, matched through the per-pixel depth and
//     the poses (pretrain/correspondence.h), contrasted by a symmetric InfoNCE against the
//     other matches of the pair (Pri3D: T 0.4);
//   - the geometric prior: the pair's depth fused into a coloured point cloud in the first
//     view's frame, encoded by a PointNet (per-point MLP + global max pool; Pri3D uses a sparse
//     3-D U-Net), and each pixel's feature contrasted with the feature of the point it sees
//     (2D-3D InfoNCE through linear heads).
// No geometric augmentation (correspondences are pixel-exact); only the encoder is kept.
// Needs the captures' per-pixel depth (episodes/depth/, `floc synth targets`) and poses.
// Log columns: match_top1 (an anchor's nearest feature in the partner is its match) and
// point_top1 (a pixel's nearest point feature is its own point).
#include <memory>
#include <vector>

#include "pretrain/method.h"

namespace floc {
class ConfigNode;
}

namespace floc::pretrain {

struct Pri3dOptions {
  double tau = 0.4;             // both InfoNCE terms (Pri3D's nceT)
  int feature_dim = 64;         // decoder output and the 2D-3D heads
  int matches = 128;            // matches sampled per pair (Pri3D: 1,024 at 240 x 320)
  double min_overlap = 0.2;     // a partner sees at least this fraction of a capture's samples
  double max_distance_m = 4.0;  // partner candidates: same floor, this close
  double tol_abs_m = 0.05, tol_rel = 0.05;  // depth agreement of a match (Pri3D: 0.05 m)
  int depth_step = 4;         // full-resolution pixels between the stored depth samples
  double point_weight = 1.0;  // weight of the 2D-3D term (0: view invariance only)
  int points = 256;           // points of a pair's cloud (half from each view)
  int point_hidden = 128;     // PointNet width
};
// The `pri3d:` section: the keys above.
Pri3dOptions LoadPri3dOptions(const ConfigNode& section);
std::shared_ptr<const MethodSpec> LoadPri3d(const ConfigNode& section,
                                            const PretrainOptions& common);

// The symmetric InfoNCE of matched features a[p, m] <-> b[p, m] ([P, M, C], normalized inside)
// within each pair p, over its valid matches (valid [P, M] bool; invalid rows and columns take
// no part); the mean over valid matches of the a->b and b->a cross-entropies. top1 (optional):
// the fraction of valid a[p, m] whose most similar valid b[p, .] is b[p, m].
torch::Tensor PairwiseInfoNce(const torch::Tensor& a, const torch::Tensor& b,
                              const torch::Tensor& valid, double tau, double* top1 = nullptr);

// PointNet-lite: points [P, N, in] (xyz and per-point attributes) -> per-point features
// [P, N, out]: a shared MLP, the cloud's max-pooled feature appended to each point, a second
// shared MLP.
class PointNetImpl : public torch::nn::Module {
 public:
  PointNetImpl(int in, int hidden, int out);
  torch::Tensor forward(const torch::Tensor& points);
  torch::nn::Sequential local{nullptr}, head{nullptr};
};
TORCH_MODULE(PointNet);

// The channels of a torchvision ResNet's layer1..last_layer outputs (a DenseDecoder's input).
std::vector<int> ResNetLayerChannels(const models::ResNetOptions& trunk);

// The dense decoder: ResNet layer1..layer4 outputs -> [B, out, H/4, W/4] (FPN: 1x1 laterals,
// nearest upsampling, sums, a 3x3 conv).
class DenseDecoderImpl : public torch::nn::Module {
 public:
  DenseDecoderImpl(const std::vector<int>& channels, int width, int out);
  torch::Tensor forward(const std::vector<torch::Tensor>& layers);
  std::vector<torch::nn::Conv2d> lateral;
  torch::nn::Conv2d smooth{nullptr}, proj{nullptr};
};
TORCH_MODULE(DenseDecoder);

}  // namespace floc::pretrain
