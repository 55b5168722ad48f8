#include "pretrain/methods/ecl.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/dist/distributed.h"
#include "pretrain/correspondence.h"
#include "pretrain/image_bank.h"
#include "pretrain/methods/cross_modal.h"
#include "pretrain/methods/pri3d.h"
#include "pretrain/methods/simclr.h"

namespace floc::pretrain {

std::vector<std::vector<int64_t>> CaptureWindows(const std::vector<int>& scene,
                                                 const std::vector<int>& position,
                                                 const std::vector<double>& yaw, int size) {
  std::map<std::pair<int, int>, std::vector<int64_t>> at;
  for (size_t i = 0; i < scene.size(); ++i)
    at[{scene[i], position[i]}].push_back(static_cast<int64_t>(i));
  std::vector<std::vector<int64_t>> out;
  for (auto& [key, w] : at) {
    if (static_cast<int>(w.size()) != size) continue;
    const double y0 = yaw[static_cast<size_t>(w[0])];
    auto rel = [&](int64_t i) {
      double d = std::fmod(yaw[static_cast<size_t>(i)] - y0, 2 * M_PI);
      return d < 0 ? d + 2 * M_PI : d;
    };
    std::stable_sort(w.begin(), w.end(), [&](int64_t a, int64_t b) { return rel(a) < rel(b); });
    out.push_back(w);
  }
  return out;
}

WindowBatches::WindowBatches(const Collection& c, int window, std::string method)
    : window_(window), method_(std::move(method)) {
  RequireCapturePoses(c, method_);
  for (size_t i = 0; i < c.meta.size(); ++i) {
    scene_.push_back(c.meta[i].scene);
    position_.push_back(c.meta[i].position);
    yaw_.push_back(c.poses[i].yaw_rad);
  }
}

int64_t WindowBatches::Begin(const std::vector<int64_t>& bank_rows, std::mt19937_64& rng,
                             size_t min_windows) {
  if (windows_.empty()) {
    std::vector<int> scene, position;
    std::vector<double> yaw;
    for (int64_t row : bank_rows) {
      scene.push_back(scene_[static_cast<size_t>(row)]);
      position.push_back(position_[static_cast<size_t>(row)]);
      yaw.push_back(yaw_[static_cast<size_t>(row)]);
    }
    windows_ = CaptureWindows(scene, position, yaw, window_);
    if (windows_.size() < min_windows) {
      throw Error(fmt::format(
          "{}: {} capture positions with exactly {} training captures ({}.window; {} needed)",
          method_, windows_.size(), window_, method_, min_windows));
    }
    spdlog::info("pretrain: {} windows: {} positions of {} captures", method_, windows_.size(),
                 window_);
    cycle_ = ShuffledCycle(static_cast<int64_t>(windows_.size()), rng);
  }
  return static_cast<int64_t>(windows_.size()) * window_;
}

Batch WindowBatches::Sample(int size, ShuffledCycle& images, std::mt19937_64& rng) {
  Batch b;
  while (static_cast<int>(b.items.size()) + window_ <= size) {
    const auto& w = windows_[static_cast<size_t>(cycle_.Next(rng))];
    b.items.insert(b.items.end(), w.begin(), w.end());
  }
  while (static_cast<int>(b.items.size()) < size) b.items.push_back(images.Next(rng));
  return b;
}

std::vector<int64_t> WindowBatches::FirstsInSlice(int64_t begin, int64_t size) const {
  const int W = window_;
  std::vector<int64_t> first;
  for (int64_t g = begin + (W - begin % W) % W; g + W <= begin + size; g += W)
    first.push_back(g - begin);
  return first;
}

namespace {

namespace F = torch::nn::functional;

class Ecl final : public PretrainMethod {
 public:
  Ecl(const EclOptions& e, const MethodSetup& s)
      : e_(e),
        o_(s.options),
        windows_(s.collection, e.window, "ecl"),
        window_mlp_(torch::nn::Linear(e.window * s.dim, e.hidden), torch::nn::ReLU(),
                    torch::nn::Linear(e.hidden, e.projection_dim)),
        points_(3 + e.classes, e.point_hidden, e.projection_dim),
        action_(torch::nn::Linear(2 * s.dim, 256), torch::nn::ReLU(), torch::nn::Linear(256, 2)) {
    const Collection& c = s.collection;
    cam_ = LoadCaptureCamera(o_.data.episodes_dir, "ecl");
    poses_ = c.poses;
    grids_ = LoadCaptureGrids(o_.data.episodes_dir, c.images, cam_, e_.depth_step, true, s.threads,
                              "ecl");
    for (size_t i = 0; i < grids_.size(); ++i) {
      for (uint8_t k : grids_[i].classes) {
        if (k >= e_.classes) {
          throw Error(fmt::format("{}/classes/{}: class id {} (ecl.classes is {})",
                                  o_.data.episodes_dir, c.images[i], k, e_.classes));
        }
      }
    }
  }

  std::vector<torch::nn::Module*> Heads() override {
    return {window_mlp_.ptr().get(), points_.get(), action_.ptr().get()};
  }

  int64_t BeginEpoch(const EpochContext& ctx, std::mt19937_64& rng) override {
    const int64_t images = windows_.Begin(ctx.bank_rows, rng, 2);
    window_top1_.Reset();
    action_acc_.Reset();
    return images;
  }

  Batch SampleBatch(int size, ShuffledCycle& images, std::mt19937_64& rng) override {
    return windows_.Sample(size, images, rng);
  }

  torch::Tensor Loss(StyleEncoder& enc, const StepInput& in, std::mt19937_64& rng) override {
    const int W = e_.window;
    const torch::Tensor x = Normalize(in.images.narrow(0, in.begin, in.size));
    const torch::Tensor emb = enc->forward(x);  // [n, d]
    const std::vector<int64_t> first = windows_.FirstsInSlice(in.begin, in.size);
    const int64_t P = static_cast<int64_t>(first.size());
    if (P < 2) return emb.sum() * 0.0;
    const auto rows = in.bank_rows.accessor<int64_t, 1>();
    const int per = std::max(1, e_.points / W), N = per * W;
    torch::Tensor cloud = torch::zeros({P, N, 3 + e_.classes});
    auto cl = cloud.accessor<float, 3>();
    std::vector<int64_t> win_idx, a_idx, b_idx;
    std::vector<int64_t> labels;
    std::bernoulli_distribution swap(0.5);
    for (int64_t k = 0; k < P; ++k) {
      const int64_t f = first[static_cast<size_t>(k)];
      const size_t i0 = static_cast<size_t>(rows[in.begin + f]);
      int n = 0;
      for (int v = 0; v < W; ++v) {
        win_idx.push_back(f + v);
        const size_t iv = static_cast<size_t>(rows[in.begin + f + v]);
        const DepthGrid& d = grids_[iv];
        const std::vector<int> have =
            ShuffledSamplesWithDepth(d, rng, "ecl: a capture without depth in its window");
        for (int j = 0; j < per; ++j, ++n) {
          const int s = have[static_cast<size_t>(j) % have.size()];
          const CameraPoint q = MoveToView(
              Unproject(cam_, d.U(s % d.cols), d.V(s / d.cols), d.depth_m[static_cast<size_t>(s)]),
              poses_[iv], poses_[i0]);
          cl[k][n][0] = static_cast<float>(q.fwd / 5.0);
          cl[k][n][1] = static_cast<float>(q.left / 5.0);
          cl[k][n][2] = static_cast<float>(q.up / 5.0);
          cl[k][n][3 + d.classes[static_cast<size_t>(s)]] = 1.0f;
        }
        // Inverse dynamics: view v and the next heading (turned left), in a random order.
        const int64_t a = f + v, b = f + (v + 1) % W;
        const bool swapped = swap(rng);
        a_idx.push_back(swapped ? b : a);
        b_idx.push_back(swapped ? a : b);
        labels.push_back(swapped ? 0 : 1);  // 1: the second is the first turned left
      }
    }
    const int64_t d = emb.size(1);
    const torch::Tensor win =
        window_mlp_->forward(emb.index_select(0, torch::tensor(win_idx)).reshape({P, W * d}));
    const torch::Tensor pts = std::get<0>(points_->forward(cloud).max(1));  // [P, proj]
    window_top1_.Add(F::normalize(win, F::NormalizeFuncOptions().dim(1)),
                     F::normalize(pts, F::NormalizeFuncOptions().dim(1)));
    const torch::Tensor nce = AlignInfoNceLoss(win, pts, e_.tau);
    const torch::Tensor logits = action_->forward(torch::cat(
        {emb.index_select(0, torch::tensor(a_idx)), emb.index_select(0, torch::tensor(b_idx))}, 1));
    const torch::Tensor target = torch::tensor(labels);
    action_acc_.AddRate(
        (logits.detach().argmax(1) == target).to(torch::kFloat).mean().item<double>());
    return F::cross_entropy(logits, target) + e_.nce_weight * nce;
  }

  std::vector<std::string> LogColumns() const override { return {"window_top1", "action_acc"}; }
  std::vector<double> EndEpoch(StyleEncoder&, const EpochEnd&, dist::Distributed& dd,
                               std::mt19937_64&) override {
    return {window_top1_.EpochMean(dd), action_acc_.EpochMean(dd)};
  }

 private:
  EclOptions e_;
  const PretrainOptions& o_;
  ViewCamera cam_;
  std::vector<geometry::Pose2> poses_;  // per collection image
  std::vector<DepthGrid> grids_;
  WindowBatches windows_;
  torch::nn::Sequential window_mlp_;
  PointNet points_;
  torch::nn::Sequential action_;
  RetrievalTop1 window_top1_, action_acc_;
};

}  // namespace

EclOptions LoadEclOptions(const ConfigNode& n) {
  EclOptions o;
  o.tau = n.GetDouble("tau", o.tau, 1e-4, 10.0);
  o.nce_weight = n.GetDouble("nce_weight", o.nce_weight, 0.0, 100.0);
  o.projection_dim = n.GetInt("projection_dim", o.projection_dim, 1, 100000);
  o.hidden = n.GetInt("hidden", o.hidden, 1, 100000);
  o.window = n.GetInt("window", o.window, 2, 64);
  o.points = n.GetInt("points", o.points, 2, 100000);
  o.point_hidden = n.GetInt("point_hidden", o.point_hidden, 2, 100000);
  o.depth_step = n.GetInt("depth_step", o.depth_step, 1, 256);
  o.classes = n.GetInt("classes", o.classes, 2, 256);
  n.Finish();
  return o;
}

std::shared_ptr<const MethodSpec> LoadEcl(const ConfigNode& section,
                                          const PretrainOptions& /*common*/) {
  return std::make_shared<OptionsSpec<Ecl, EclOptions>>(LoadEclOptions(section));
}

}  // namespace floc::pretrain
