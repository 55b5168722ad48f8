#include "pretrain/methods/crl.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "floc/core/config.h"
#include "floc/dist/distributed.h"
#include "pretrain/image_bank.h"
#include "pretrain/methods/simclr.h"

namespace floc::pretrain {

torch::Tensor NtXentPerImage(const torch::Tensor& z1, const torch::Tensor& z2, double tau) {
  const int64_t b = z1.size(0);
  const auto norm = torch::nn::functional::NormalizeFuncOptions().dim(1).eps(1e-8);
  const torch::Tensor z = torch::nn::functional::normalize(torch::cat({z1, z2}, 0), norm);
  torch::Tensor sim = torch::matmul(z, z.t()) / tau;
  sim = sim.masked_fill(torch::eye(2 * b, torch::kBool), -1e9);
  const torch::Tensor idx = torch::arange(2 * b, torch::kLong);
  const torch::Tensor target = torch::cat({idx.slice(0, b), idx.slice(0, 0, b)});
  const torch::Tensor ce = torch::nn::functional::cross_entropy(
      sim, target, torch::nn::functional::CrossEntropyFuncOptions().reduction(torch::kNone));
  return 0.5 * (ce.slice(0, 0, b) + ce.slice(0, b, 2 * b));
}

std::vector<int64_t> SelectByScore(const std::vector<double>& score, int count,
                                   const std::vector<int64_t>& taken, double temperature,
                                   std::mt19937_64& rng) {
  const size_t n = score.size();
  std::vector<double> w(n);
  const double top = *std::max_element(score.begin(), score.end());
  for (size_t i = 0; i < n; ++i) w[i] = std::exp((score[i] - top) / temperature);
  for (int64_t t : taken) w[static_cast<size_t>(t)] = 0;
  std::vector<int64_t> out;
  // Sequential draws without replacement (a drawn item's weight drops to zero).
  for (int k = 0; k < count; ++k) {
    double total = 0;
    for (double v : w) total += v;
    if (!(total > 0)) break;
    std::uniform_real_distribution<double> u(0.0, total);
    double x = u(rng);
    size_t i = 0;
    for (; i + 1 < n; ++i) {
      if (x < w[i]) break;
      x -= w[i];
    }
    out.push_back(static_cast<int64_t>(i));
    w[i] = 0;
  }
  return out;
}

namespace {

class Crl final : public PretrainMethod {
 public:
  Crl(const CrlOptions& c, const MethodSetup& s)
      : c_(c), o_(s.options), proj_(ProjectionHead(s.dim, c.projection_dim)) {}

  std::vector<torch::nn::Module*> Heads() override { return {proj_.ptr().get()}; }
  int64_t BeginEpoch(const EpochContext& ctx, std::mt19937_64& /*rng*/) override {
    if (stored_.empty()) stored_.assign(ctx.meta.size(), kUnseen);
    gain_sum_ = 0;
    batches_ = 0;
    return static_cast<int64_t>(ctx.meta.size());
  }
  Batch SampleBatch(int size, ShuffledCycle& images, std::mt19937_64& rng) override {
    const int uniform = std::max(1, static_cast<int>(std::lround(size * c_.uniform_fraction)));
    Batch b;
    std::set<int64_t> seen;
    while (static_cast<int>(b.items.size()) < uniform) {
      const int64_t i = images.Next(rng);
      if (seen.insert(i).second) b.items.push_back(i);
    }
    // Unseen images score above every seen one, so they are visited first.
    std::vector<double> score(stored_.size());
    double seen_max = 0;
    for (double v : stored_)
      if (v != kUnseen) seen_max = std::max(seen_max, v);
    for (size_t i = 0; i < stored_.size(); ++i)
      score[i] = stored_[i] == kUnseen ? seen_max + 10 * c_.temperature : stored_[i];
    const std::vector<int64_t> picked =
        SelectByScore(score, size - uniform, b.items, c_.temperature, rng);
    double u_mean = 0, p_mean = 0;
    for (int64_t i : b.items) u_mean += score[static_cast<size_t>(i)] / b.items.size();
    for (int64_t i : picked)
      p_mean += score[static_cast<size_t>(i)] / std::max<size_t>(1, picked.size());
    b.items.insert(b.items.end(), picked.begin(), picked.end());
    // Top up from the cycle when the pool is smaller than the batch.
    while (static_cast<int>(b.items.size()) < size) b.items.push_back(images.Next(rng));
    gain_sum_ += p_mean - u_mean;
    ++batches_;
    return b;
  }
  torch::Tensor Loss(StyleEncoder& enc, const StepInput& in, std::mt19937_64& rng) override {
    const torch::Tensor z1 = proj_->forward(
        enc->forward(Augment(in.images, o_.augment, rng).narrow(0, in.begin, in.size)));
    const torch::Tensor z2 = proj_->forward(
        enc->forward(Augment(in.images, o_.augment, rng).narrow(0, in.begin, in.size)));
    const torch::Tensor per = NtXentPerImage(z1, z2, c_.tau);
    // This rank's per-image losses at their places in the global batch (the others zero).
    pending_.assign(static_cast<size_t>(in.global), 0.0);
    const torch::Tensor d = per.detach().to(torch::kDouble).contiguous();
    for (int64_t k = 0; k < in.size; ++k) pending_[in.begin + k] = d.data_ptr<double>()[k];
    return per.mean();
  }
  // Every rank stores the whole global batch's losses, so that the next draw is the same on all.
  void AfterStep(const StepInput& in, dist::Distributed& dd) override {
    if (dd.active()) pending_ = dd.AllReduceSum(pending_);
    for (int64_t k = 0; k < in.global; ++k)
      stored_[static_cast<size_t>(in.batch.items[k])] = pending_[static_cast<size_t>(k)];
  }
  std::vector<std::string> LogColumns() const override { return {"selection_gain"}; }
  std::vector<double> EndEpoch(StyleEncoder&, const EpochEnd&, dist::Distributed&,
                               std::mt19937_64&) override {
    return {batches_ ? gain_sum_ / batches_ : std::numeric_limits<double>::quiet_NaN()};
  }

 private:
  static constexpr double kUnseen = -1.0;
  CrlOptions c_;
  const PretrainOptions& o_;
  torch::nn::Sequential proj_;
  std::vector<double> stored_;   // per training row: its last NT-Xent loss, or kUnseen
  std::vector<double> pending_;  // the current step's per-image losses
  double gain_sum_ = 0;
  int batches_ = 0;
};

}  // namespace

CrlOptions LoadCrlOptions(const ConfigNode& n) {
  CrlOptions o;
  o.tau = n.GetDouble("tau", o.tau, 1e-4, 10.0);
  o.projection_dim = n.GetInt("projection_dim", o.projection_dim, 1, 100000);
  o.temperature = n.GetDouble("temperature", o.temperature, 1e-4, 100.0);
  o.uniform_fraction = n.GetDouble("uniform_fraction", o.uniform_fraction, 0.0, 1.0);
  n.Finish();
  return o;
}

std::shared_ptr<const MethodSpec> LoadCrl(const ConfigNode& section,
                                          const PretrainOptions& /*common*/) {
  return std::make_shared<OptionsSpec<Crl, CrlOptions>>(LoadCrlOptions(section));
}

}  // namespace floc::pretrain
