#pragma once
// SimCLR (Table 6): two augmented views of each image, a projection head, NT-Xent over the
// batch (a rank's negatives are its slice's other images). Batches cycle over the training
// images; the epoch's clustering only feeds the log.
#include <memory>

#include "pretrain/method.h"

namespace floc {
class ConfigNode;
}

namespace floc::pretrain {

struct SimClrOptions {
  double tau = 0.2;
  int projection_dim = 128;
};
// The `simclr:` section: tau, projection_dim.
SimClrOptions LoadSimClrOptions(const ConfigNode& section);
std::shared_ptr<const MethodSpec> LoadSimClr(const ConfigNode& section,
                                             const PretrainOptions& common);

// The projection head of the contrastive alternatives: Linear(dim, dim), ReLU, Linear(dim, out).
torch::nn::Sequential ProjectionHead(int dim, int out);
// A global batch of `size` images from the cycle over the training rows.
Batch UniformBatch(int size, ShuffledCycle& images, std::mt19937_64& rng);

// The log column of the cross-modal alternatives (depth_align, ego2map): how often an image's
// embedding a[i] picks its own partner b[i] among the slice's, averaged over an epoch's steps
// and the ranks.
class RetrievalTop1 {
 public:
  void Reset() {
    sum_ = 0;
    steps_ = 0;
  }
  void Add(const torch::Tensor& a, const torch::Tensor& b);
  // One step's rate measured by the method itself.
  void AddRate(double rate) {
    sum_ += rate;
    ++steps_;
  }
  double EpochMean(dist::Distributed& dd);

 private:
  double sum_ = 0;
  int steps_ = 0;
};

}  // namespace floc::pretrain
