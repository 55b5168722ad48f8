#pragma once
// The trainable parts of the pre-training: the room style encoder F_theta (ResNet trunk, global
// average pool, L2 norm), the style network E_s ("same room?" from two embeddings), the
// cluster-level contrastive loss against a centroid memory (paper eq. 4), the balanced pair
// sampling for E_s (eq. 5), NT-Xent for the SimCLR alternative, and the image-depth alignment
// loss of the cross-modal (3DP-style) alternative.
#include <torch/torch.h>

#include <random>
#include <vector>

#include "floc/models/resnet.h"

namespace floc::pretrain {

class StyleEncoderImpl : public torch::nn::Module {
 public:
  explicit StyleEncoderImpl(const models::ResNetOptions& trunk);
  // [B,3,H,W] -> [B,d], rows of unit length.
  torch::Tensor forward(const torch::Tensor& images);
  int dim() const { return trunk->OutChannels(); }
  models::ResNet trunk{nullptr};
};
TORCH_MODULE(StyleEncoder);

// E_s: symmetric in its inputs (features |a - b| and a * b), two layers, one logit.
class StyleNetImpl : public torch::nn::Module {
 public:
  StyleNetImpl(int dim, int hidden);
  torch::Tensor forward(const torch::Tensor& a, const torch::Tensor& b);  // logits [P]
  torch::nn::Linear fc1{nullptr}, fc2{nullptr};
};
TORCH_MODULE(StyleNet);

// L_C = mean_i -log softmax_k(f_i . phi_k / tau)[label_i]; f [B,d], labels [B] (int64, >= 0),
// memory [K,d].
torch::Tensor ClusterContrastLoss(const torch::Tensor& f, const torch::Tensor& labels,
                                  const torch::Tensor& memory, double tau);
// Momentum update of the centroid memory with a batch (no autograd): for each cluster in the
// batch, phi_k <- normalize(m phi_k + (1 - m) mean of its batch embeddings).
void UpdateMemory(torch::Tensor& memory, const torch::Tensor& f, const torch::Tensor& labels,
                  double momentum);

struct PairSample {
  std::vector<int64_t> a, b;
  std::vector<float> target;  // 1: same label
  int positives() const;
};
// Balanced pairs among a batch's labels: as many same-label as different-label pairs (the
// smaller of what exists and max_pairs / 2 each), drawn without repetition.
PairSample SampleBalancedPairs(const std::vector<int>& labels, int max_pairs, std::mt19937_64& rng);

// SimCLR's NT-Xent over two views z1, z2 [B,d] (normalized inside), temperature tau.
torch::Tensor NtXentLoss(const torch::Tensor& z1, const torch::Tensor& z2, double tau);

// Cross-modal InfoNCE between paired embeddings a[i] (images) and b[i] (their depth profiles),
// both [B,d] (normalized inside): the mean of the image->depth and depth->image cross-entropies
// of the logits a b^T / tau with the diagonal as targets.
torch::Tensor AlignInfoNceLoss(const torch::Tensor& a, const torch::Tensor& b, double tau);

// Per-image column profiles [B,C] (e.g. planar depths) under each image's crop / flip affine
// theta [B,2,3] (output -> input, normalized coordinates, align_corners = false, as
// affine_grid uses it): row b, column j reads the input at x = theta[b,0,0] x_j + theta[b,0,2],
// linearly interpolated, clamped at the borders. Planar depth belongs to the image column, so
// cropping the image only moves it.
torch::Tensor ResampleColumns(const torch::Tensor& columns, const torch::Tensor& theta);

// The depth branch of the alignment: log planar depths [B,C] -> [B,out] (three linear layers).
class DepthNetImpl : public torch::nn::Module {
 public:
  DepthNetImpl(int columns, int hidden, int out);
  torch::Tensor forward(const torch::Tensor& log_depth);
  torch::nn::Sequential net{nullptr};
};
TORCH_MODULE(DepthNet);

}  // namespace floc::pretrain
