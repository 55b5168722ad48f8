#include "pretrain/networks.h"

#include <algorithm>
#include <set>

#include "floc/core/error.h"

namespace floc::pretrain {

StyleEncoderImpl::StyleEncoderImpl(const models::ResNetOptions& t) {
  models::ResNetOptions o = t;
  o.include_fc = false;
  trunk = register_module("trunk", models::ResNet(o));
}

torch::Tensor StyleEncoderImpl::forward(const torch::Tensor& images) {
  const torch::Tensor f = trunk->forward(images).mean({2, 3});
  return torch::nn::functional::normalize(
      f, torch::nn::functional::NormalizeFuncOptions().dim(1).eps(1e-8));
}

StyleNetImpl::StyleNetImpl(int dim, int hidden) {
  fc1 = register_module("fc1", torch::nn::Linear(2 * dim, hidden));
  fc2 = register_module("fc2", torch::nn::Linear(hidden, 1));
}

torch::Tensor StyleNetImpl::forward(const torch::Tensor& a, const torch::Tensor& b) {
  return fc2->forward(torch::relu(fc1->forward(torch::cat({(a - b).abs(), a * b}, 1)))).squeeze(1);
}

torch::Tensor ClusterContrastLoss(const torch::Tensor& f, const torch::Tensor& labels,
                                  const torch::Tensor& memory, double tau) {
  return torch::nn::functional::cross_entropy(torch::matmul(f, memory.t()) / tau, labels);
}

void UpdateMemory(torch::Tensor& memory, const torch::Tensor& f, const torch::Tensor& labels,
                  double m) {
  torch::NoGradGuard no_grad;
  const int64_t k = memory.size(0);
  const torch::Tensor sums = torch::zeros_like(memory).index_add_(0, labels, f.detach());
  const torch::Tensor counts =
      torch::zeros({k}, f.options()).index_add_(0, labels, torch::ones({f.size(0)}, f.options()));
  const torch::Tensor present = counts > 0;
  const torch::Tensor means = sums / counts.clamp_min(1).unsqueeze(1);
  const torch::Tensor mixed = torch::nn::functional::normalize(
      m * memory + (1 - m) * means, torch::nn::functional::NormalizeFuncOptions().dim(1).eps(1e-8));
  memory = torch::where(present.unsqueeze(1), mixed, memory);
}

int PairSample::positives() const {
  int p = 0;
  for (float t : target) p += t > 0.5f;
  return p;
}

PairSample SampleBalancedPairs(const std::vector<int>& labels, int max_pairs,
                               std::mt19937_64& rng) {
  std::vector<std::pair<int64_t, int64_t>> pos, neg;
  const int64_t n = static_cast<int64_t>(labels.size());
  for (int64_t i = 0; i < n; ++i) {
    for (int64_t j = i + 1; j < n; ++j) (labels[i] == labels[j] ? pos : neg).emplace_back(i, j);
  }
  const size_t m =
      std::min({pos.size(), neg.size(), static_cast<size_t>(std::max(0, max_pairs / 2))});
  std::shuffle(pos.begin(), pos.end(), rng);
  std::shuffle(neg.begin(), neg.end(), rng);
  PairSample s;
  for (size_t k = 0; k < m; ++k) {
    for (const auto& [v, t] : {std::make_pair(pos[k], 1.0f), std::make_pair(neg[k], 0.0f)}) {
      s.a.push_back(v.first);
      s.b.push_back(v.second);
      s.target.push_back(t);
    }
  }
  return s;
}

torch::Tensor NtXentLoss(const torch::Tensor& z1, const torch::Tensor& z2, double tau) {
  const int64_t b = z1.size(0);
  const auto norm = torch::nn::functional::NormalizeFuncOptions().dim(1).eps(1e-8);
  const torch::Tensor z = torch::nn::functional::normalize(torch::cat({z1, z2}, 0), norm);
  torch::Tensor sim = torch::matmul(z, z.t()) / tau;
  sim = sim.masked_fill(torch::eye(2 * b, torch::kBool), -1e9);  // a view is not its own positive
  const torch::Tensor idx = torch::arange(2 * b, torch::kLong);
  const torch::Tensor target = torch::cat({idx.slice(0, b), idx.slice(0, 0, b)});  // i <-> i + b
  return torch::nn::functional::cross_entropy(sim, target);
}

torch::Tensor AlignInfoNceLoss(const torch::Tensor& a, const torch::Tensor& b, double tau) {
  const auto norm = torch::nn::functional::NormalizeFuncOptions().dim(1).eps(1e-8);
  const torch::Tensor logits = torch::matmul(torch::nn::functional::normalize(a, norm),
                                             torch::nn::functional::normalize(b, norm).t()) /
                               tau;
  const torch::Tensor target = torch::arange(a.size(0), torch::kLong);
  return 0.5 * (torch::nn::functional::cross_entropy(logits, target) +
                torch::nn::functional::cross_entropy(logits.t(), target));
}

torch::Tensor ResampleColumns(const torch::Tensor& depth, const torch::Tensor& theta) {
  const int64_t b = depth.size(0), c = depth.size(1);
  const torch::Tensor x_out = (2 * torch::arange(c, torch::kFloat) + 1) / c - 1;
  const torch::Tensor x_in = theta.select(1, 0).select(1, 0).unsqueeze(1) * x_out.unsqueeze(0) +
                             theta.select(1, 0).select(1, 2).unsqueeze(1);  // [B, C]
  const torch::Tensor grid =
      torch::stack({x_in, torch::zeros_like(x_in)}, 2).unsqueeze(1);  // [B, 1, C, 2]
  namespace F = torch::nn::functional;
  return F::grid_sample(depth.view({b, 1, 1, c}), grid,
                        F::GridSampleFuncOptions()
                            .mode(torch::kBilinear)
                            .padding_mode(torch::kBorder)
                            .align_corners(false))
      .view({b, c});
}

DepthNetImpl::DepthNetImpl(int columns, int hidden, int out) {
  net = register_module("net",
                        torch::nn::Sequential(torch::nn::Linear(columns, hidden), torch::nn::ReLU(),
                                              torch::nn::Linear(hidden, hidden), torch::nn::ReLU(),
                                              torch::nn::Linear(hidden, out)));
}

torch::Tensor DepthNetImpl::forward(const torch::Tensor& log_depth) {
  return net->forward(log_depth);
}

}  // namespace floc::pretrain
