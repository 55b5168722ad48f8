#pragma once
// The trainable parts of the pre-training: the room style encoder F_theta (ResNet trunk, global
// average pool, L2 norm), the style network E_s ("same room?" from two embeddings), the
// cluster-level contrastive loss against a centroid memory (paper eq. 4), the balanced pair
// sampling for E_s (eq. 5), and NT-Xent for the SimCLR alternative.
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
torch::Tensor ClusterContrastLoss(const torch::Tensor& f, const torch::Tensor& labels, const torch::Tensor& memory,
                                  double tau);
// Momentum update of the centroid memory with a batch (no autograd): for each cluster in the
// batch, phi_k <- normalize(m phi_k + (1 - m) mean of its batch embeddings).
void UpdateMemory(torch::Tensor& memory, const torch::Tensor& f, const torch::Tensor& labels, double momentum);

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

}  // namespace floc::pretrain
