#include "pretrain/methods/room_style.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/dist/distributed.h"
#include "floc/models/state_dict.h"
#include "pretrain/embedding.h"
#include "pretrain/image_bank.h"

namespace floc::pretrain {
namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();

// E_s on held-out images against the true rooms (EVALUATION ONLY): balanced same-room /
// different-room pairs inside each scene; returns accuracy at 0.5 (NaN without pairs).
double HeldOutStyleAccuracy(StyleNet& net, const Embeddings& f, const std::vector<int>& rooms,
                            const std::vector<int>& scenes, std::mt19937_64& rng) {
  std::map<int, std::vector<int>> by_scene;
  for (size_t i = 0; i < rooms.size(); ++i) {
    if (rooms[i] >= 0) by_scene[scenes[i]].push_back(static_cast<int>(i));
  }
  std::vector<int64_t> a, b;
  std::vector<float> t;
  for (const auto& [s, ids] : by_scene) {
    std::vector<int> labels;
    for (int i : ids) labels.push_back(rooms[i]);
    const PairSample p = SampleBalancedPairs(labels, 200, rng);
    for (size_t k = 0; k < p.a.size(); ++k) {
      a.push_back(ids[p.a[k]]);
      b.push_back(ids[p.b[k]]);
      t.push_back(p.target[k]);
    }
  }
  if (a.empty()) return kNone;
  torch::NoGradGuard no_grad;
  net->eval();
  const torch::Tensor ft = ToTensor(f);
  const torch::Tensor ia = torch::tensor(a), ib = torch::tensor(b), tt = torch::tensor(t);
  const torch::Tensor pred =
      (net->forward(ft.index_select(0, ia), ft.index_select(0, ib)) > 0).to(torch::kFloat);
  net->train();
  return (pred == tt).to(torch::kFloat).mean().item<double>();
}

class RoomStyle final : public PretrainMethod {
 public:
  RoomStyle(const RoomStyleOptions& r, const MethodSetup& s)
      : r_(r), o_(s.options), style_(s.dim, r.style_hidden), lambda_(r.lambda) {}

  std::vector<torch::nn::Module*> Heads() override { return {style_.get()}; }
  double ClusteringLambda() const override { return lambda_; }

  int64_t BeginEpoch(const EpochContext& ctx, std::mt19937_64& /*rng*/) override {
    const Clustering& cl = ctx.clustering;
    if (r_.lambda_learnable) {
      // Calibrated on this epoch's pseudo-labels (see FitLambda), used at the next clustering.
      const LambdaFit fit =
          FitLambda(ctx.embeddings, ctx.meta, cl.labels, ctx.graph, r_.max_lambda);
      if (fit.ok) lambda_ = fit.lambda;
      spdlog::info("pretrain: lambda fit a={:.3f} l={:.3f} on {} pairs -> lambda {:.3f}{}", fit.a,
                   fit.l, fit.pairs, lambda_, fit.ok ? "" : " (fit rejected, unchanged)");
    }
    labels_ = cl.labels;
    members_.assign(cl.clusters, {});
    int64_t clustered = 0;
    for (size_t i = 0; i < cl.labels.size(); ++i) {
      if (cl.labels[i] >= 0) {
        members_[cl.labels[i]].push_back(static_cast<int64_t>(i));
        ++clustered;
      }
    }
    memory_ = ToTensor(Centroids(ctx.embeddings, cl));
    if (cl.clusters < 2) {
      throw Error(
          fmt::format("pretrain: epoch {}: {} clusters of at least {} images; lower "
                      "clustering.min_cluster_size or raise graph.k",
                      ctx.epoch + 1, cl.clusters, o_.clustering.min_cluster_size));
    }
    cluster_order_.resize(cl.clusters);
    std::iota(cluster_order_.begin(), cluster_order_.end(), 0);
    next_cluster_ = cluster_order_.size();
    steps_ = 0;
    lc_sum_ = lp_sum_ = acc_sum_ = 0;
    return clustered;
  }

  // P clusters x K instances (cluster-contrast's sampler); clusters visited in a shuffled cycle.
  Batch SampleBatch(int size, ShuffledCycle& /*images*/, std::mt19937_64& rng) override {
    Batch batch;
    const int per = r_.instances_per_cluster,
              clusters_per_batch = std::min<int>(size / per, static_cast<int>(members_.size()));
    for (int p = 0; p < clusters_per_batch; ++p) {
      if (next_cluster_ >= cluster_order_.size()) {
        std::shuffle(cluster_order_.begin(), cluster_order_.end(), rng);
        next_cluster_ = 0;
      }
      std::vector<int64_t> m = members_[cluster_order_[next_cluster_++]];
      std::shuffle(m.begin(), m.end(), rng);
      for (int k = 0; k < per; ++k) {
        batch.items.push_back(m[k % m.size()]);
        batch.labels.push_back(labels_[batch.items.back()]);
      }
    }
    return batch;
  }

  torch::Tensor Loss(StyleEncoder& enc, const StepInput& in, std::mt19937_64& rng) override {
    const std::vector<int>& labels = in.batch.labels;
    features_ = enc->forward(Augment(in.images, o_.augment, rng).narrow(0, in.begin, in.size));
    slice_labels_ = torch::tensor(
        std::vector<int64_t>(labels.begin() + in.begin, labels.begin() + in.begin + in.size));
    const torch::Tensor lc = ClusterContrastLoss(features_, slice_labels_, memory_, r_.tau);
    // Pairs inside each slice, drawn for every slice on every rank (the draws stay in step).
    const int64_t share = (in.global + in.world - 1) / in.world;
    PairSample ps;
    for (int r = 0; r < in.world; ++r) {
      const int64_t ra = std::min(in.global, r * share), rb = std::min(in.global, ra + share);
      PairSample p = SampleBalancedPairs(std::vector<int>(labels.begin() + ra, labels.begin() + rb),
                                         r_.pairs_per_batch, rng);
      if (r == in.rank) ps = std::move(p);
    }
    torch::Tensor lp = torch::zeros({});
    if (!ps.a.empty()) {
      const torch::Tensor logits = style_->forward(features_.index_select(0, torch::tensor(ps.a)),
                                                   features_.index_select(0, torch::tensor(ps.b)));
      const torch::Tensor target = torch::tensor(ps.target);
      lp = torch::nn::functional::binary_cross_entropy_with_logits(logits, target);
      acc_sum_ +=
          ((logits > 0).to(torch::kFloat) == target).to(torch::kFloat).mean().item<double>();
    }
    lc_sum_ += lc.item<double>();
    lp_sum_ += lp.item<double>();
    ++steps_;
    return lc + r_.gamma * lp;
  }

  void AfterStep(const StepInput& in, dist::Distributed& dd) override {
    if (dd.active()) {
      const std::vector<int>& labels = in.batch.labels;
      UpdateMemory(memory_, dd.AllGatherRows(features_.detach()),
                   torch::tensor(std::vector<int64_t>(labels.begin(), labels.end())), r_.momentum);
    } else {
      UpdateMemory(memory_, features_, slice_labels_, r_.momentum);
    }
  }

  std::vector<std::string> LogColumns() const override {
    return {"loss_contrast", "loss_pred", "style_acc_train", "style_acc_heldout"};
  }

  std::vector<double> EndEpoch(StyleEncoder& enc, const EpochEnd& end, dist::Distributed& dd,
                               std::mt19937_64& rng) override {
    if (dd.active()) {
      const auto r = dd.AllReduceSum({lc_sum_, lp_sum_, acc_sum_});
      lc_sum_ = r[0] / dd.world();
      lp_sum_ = r[1] / dd.world();
      acc_sum_ = r[2] / dd.world();
    }
    double held = kNone;
    if (!end.held_rows.empty() && !end.held_rooms.empty()) {
      held = HeldOutStyleAccuracy(style_, end.embed(end.held_rows), end.held_rooms, end.held_scenes,
                                  rng);
    }
    const double sd = std::max(1, steps_);
    return {lc_sum_ / sd, lp_sum_ / sd, acc_sum_ / sd, held};
  }

  void Save(const std::string& run_dir) const override {
    models::WriteTensorDict(run_dir + "/style_net.pt", models::StateDict(*style_));
  }

 private:
  RoomStyleOptions r_;
  const PretrainOptions& o_;
  StyleNet style_;
  double lambda_;
  std::vector<int> labels_;
  std::vector<std::vector<int64_t>> members_;
  std::vector<int> cluster_order_;
  size_t next_cluster_ = 0;
  torch::Tensor memory_, features_, slice_labels_;
  int steps_ = 0;
  double lc_sum_ = 0, lp_sum_ = 0, acc_sum_ = 0;
};

}  // namespace

RoomStyleOptions LoadRoomStyleOptions(const ConfigNode& n, int batch_size) {
  RoomStyleOptions o;
  o.tau = n.GetDouble("tau", o.tau, 1e-4, 10.0);
  o.momentum = n.GetDouble("momentum", o.momentum, 0.0, 1.0);
  o.gamma = n.GetDouble("gamma", o.gamma, 0.0, 100.0);
  o.pairs_per_batch = n.GetInt("pairs_per_batch", o.pairs_per_batch, 2, 100000);
  o.style_hidden = n.GetInt("style_hidden", o.style_hidden, 1, 100000);
  o.instances_per_cluster = n.GetInt("instances_per_cluster", o.instances_per_cluster, 2, 100000);
  const ConfigNode r = n.Child("refinement");
  // lambda: "learnable" (the default; starts at lambda_init) or a fixed number (0: no refinement).
  const std::string lam = r.Get<std::string>("lambda", "learnable");
  o.lambda_learnable = lam == "learnable";
  if (o.lambda_learnable) {
    o.lambda = r.GetDouble("lambda_init", o.lambda, 0.0, 10.0);
  } else {
    o.lambda = r.GetDouble("lambda", 0.0, 0.0, 10.0);
    if (r.Has("lambda_init")) r.Fail("lambda_init", "only applies to lambda: learnable");
  }
  o.max_lambda = r.GetDouble("max_lambda", o.max_lambda, 0.0, 10.0);
  r.Finish();
  n.Finish();
  if (batch_size % o.instances_per_cluster != 0) {
    n.Fail("instances_per_cluster", fmt::format("must divide train.batch_size ({})", batch_size));
  }
  return o;
}

std::shared_ptr<const MethodSpec> LoadRoomStyle(const ConfigNode& section,
                                                const PretrainOptions& common) {
  return std::make_shared<OptionsSpec<RoomStyle, RoomStyleOptions>>(
      LoadRoomStyleOptions(section, common.batch_size));
}

}  // namespace floc::pretrain
