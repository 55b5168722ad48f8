#include "pretrain/methods/simclr.h"

#include <algorithm>

#include "floc/core/config.h"
#include "floc/dist/distributed.h"
#include "pretrain/image_bank.h"

namespace floc::pretrain {
namespace {

class SimClr final : public PretrainMethod {
 public:
  SimClr(const SimClrOptions& s, const MethodSetup& setup)
      : s_(s), o_(setup.options), proj_(ProjectionHead(setup.dim, s.projection_dim)) {}

  std::vector<torch::nn::Module*> Heads() override { return {proj_.ptr().get()}; }
  int64_t BeginEpoch(const EpochContext& ctx, std::mt19937_64& /*rng*/) override {
    return static_cast<int64_t>(ctx.meta.size());
  }
  Batch SampleBatch(int size, ShuffledCycle& images, std::mt19937_64& rng) override {
    return UniformBatch(size, images, rng);
  }
  torch::Tensor Loss(StyleEncoder& enc, const StepInput& in, std::mt19937_64& rng) override {
    const torch::Tensor z1 = proj_->forward(
        enc->forward(Augment(in.images, o_.augment, rng).narrow(0, in.begin, in.size)));
    const torch::Tensor z2 = proj_->forward(
        enc->forward(Augment(in.images, o_.augment, rng).narrow(0, in.begin, in.size)));
    return NtXentLoss(z1, z2, s_.tau);
  }
  std::vector<std::string> LogColumns() const override { return {}; }
  std::vector<double> EndEpoch(StyleEncoder&, const EpochEnd&, dist::Distributed&,
                               std::mt19937_64&) override {
    return {};
  }

 private:
  SimClrOptions s_;
  const PretrainOptions& o_;
  torch::nn::Sequential proj_;
};

}  // namespace

torch::nn::Sequential ProjectionHead(int dim, int out) {
  return torch::nn::Sequential(torch::nn::Linear(dim, dim), torch::nn::ReLU(),
                               torch::nn::Linear(dim, out));
}

Batch UniformBatch(int size, ShuffledCycle& images, std::mt19937_64& rng) {
  Batch batch;
  for (int k = 0; k < size; ++k) batch.items.push_back(images.Next(rng));
  return batch;
}

void RetrievalTop1::Add(const torch::Tensor& a, const torch::Tensor& b) {
  const torch::Tensor pick = torch::matmul(a.detach(), b.detach().t()).argmax(1);
  AddRate((pick == torch::arange(a.size(0), torch::kLong)).to(torch::kFloat).mean().item<double>());
}

double RetrievalTop1::EpochMean(dist::Distributed& dd) {
  if (dd.active()) sum_ = dd.AllReduceSum(std::vector<double>{sum_})[0] / dd.world();
  return sum_ / std::max(1, steps_);
}

SimClrOptions LoadSimClrOptions(const ConfigNode& n) {
  SimClrOptions o;
  o.tau = n.GetDouble("tau", o.tau, 1e-4, 10.0);
  o.projection_dim = n.GetInt("projection_dim", o.projection_dim, 1, 100000);
  n.Finish();
  return o;
}

std::shared_ptr<const MethodSpec> LoadSimClr(const ConfigNode& section,
                                             const PretrainOptions& /*common*/) {
  return std::make_shared<OptionsSpec<SimClr, SimClrOptions>>(LoadSimClrOptions(section));
}

}  // namespace floc::pretrain
