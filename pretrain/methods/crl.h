#pragma once
// A CRL-style pre-training (Du, Gan, Isola, ICCV 2021) for Table 6, without reinforcement
// learning: CRL trains a policy to pick the views on which the contrastive loss is highest; here
// the views are the rendered captures and the pick is loss-driven sampling. Each image keeps
// the per-image NT-Xent loss it had when last seen (unseen images rank first); a batch is
// `uniform_fraction` drawn by the cycle over the images (exploration) and the rest drawn with
// probability proportional to exp(loss / temperature), without repetition. The objective is
// SimCLR's (two augmented views, projection head, NT-Xent). Extra column: selection_gain (mean
// stored loss of the loss-driven picks minus that of the uniform ones, at selection time).
#include <memory>
#include <vector>

#include "pretrain/method.h"

namespace floc {
class ConfigNode;
}

namespace floc::pretrain {

struct CrlOptions {
  double tau = 0.2;  // NT-Xent temperature
  int projection_dim = 128;
  double temperature = 0.5;        // of the selection softmax over stored losses
  double uniform_fraction = 0.25;  // of each batch, drawn uniformly
};
// The `crl:` section: tau, projection_dim, temperature, uniform_fraction.
CrlOptions LoadCrlOptions(const ConfigNode& section);
std::shared_ptr<const MethodSpec> LoadCrl(const ConfigNode& section, const PretrainOptions& common);

// NT-Xent of each image (the mean of its two views' cross-entropies): [B]; its mean is
// NtXentLoss(z1, z2, tau).
torch::Tensor NtXentPerImage(const torch::Tensor& z1, const torch::Tensor& z2, double tau);

// Loss-driven selection: `count` distinct items of 0..n-1 (none of `taken`) drawn with
// probability proportional to exp(score / temperature).
std::vector<int64_t> SelectByScore(const std::vector<double>& score, int count,
                                   const std::vector<int64_t>& taken, double temperature,
                                   std::mt19937_64& rng);

}  // namespace floc::pretrain
