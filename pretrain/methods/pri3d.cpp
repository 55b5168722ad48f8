#include "pretrain/methods/pri3d.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/parallel.h"
#include "floc/dist/distributed.h"
#include "pretrain/correspondence.h"
#include "pretrain/image_bank.h"
#include "pretrain/methods/cross_modal.h"
#include "pretrain/methods/simclr.h"

namespace floc::pretrain {

namespace F = torch::nn::functional;

torch::Tensor PairwiseInfoNce(const torch::Tensor& a, const torch::Tensor& b,
                              const torch::Tensor& valid, double tau, double* top1) {
  const auto norm = F::NormalizeFuncOptions().dim(2).eps(1e-8);
  const torch::Tensor logits =
      torch::bmm(F::normalize(a, norm), F::normalize(b, norm).transpose(1, 2)) / tau;  // [P,M,M]
  const torch::Tensor cols = valid.unsqueeze(1);                                       // [P,1,M]
  const torch::Tensor vf = valid.to(torch::kFloat);
  const torch::Tensor count = vf.sum().clamp_min(1.0);
  const torch::Tensor ab = logits.masked_fill(cols.logical_not(), -1e9);
  const torch::Tensor ba = logits.transpose(1, 2).masked_fill(cols.logical_not(), -1e9);
  const torch::Tensor lab = torch::log_softmax(ab, 2).diagonal(0, 1, 2);  // [P,M]
  const torch::Tensor lba = torch::log_softmax(ba, 2).diagonal(0, 1, 2);
  if (top1) {
    const torch::Tensor hit =
        ab.detach().argmax(2) == torch::arange(a.size(1), torch::kLong).unsqueeze(0);
    *top1 = ((hit.to(torch::kFloat) * vf).sum() / count).item<double>();
  }
  return -((lab * vf).sum() + (lba * vf).sum()) / (2.0 * count);
}

PointNetImpl::PointNetImpl(int in, int hidden, int out) {
  using torch::nn::Linear;
  using torch::nn::ReLU;
  local = register_module("local", torch::nn::Sequential(Linear(in, hidden / 2), ReLU(),
                                                         Linear(hidden / 2, hidden), ReLU()));
  head = register_module(
      "head", torch::nn::Sequential(Linear(2 * hidden, hidden), ReLU(), Linear(hidden, out)));
}

torch::Tensor PointNetImpl::forward(const torch::Tensor& points) {
  const torch::Tensor l = local->forward(points);                   // [P,N,h]
  const torch::Tensor g = std::get<0>(l.max(1, /*keepdim=*/true));  // [P,1,h]
  return head->forward(torch::cat({l, g.expand_as(l)}, 2));
}

DenseDecoderImpl::DenseDecoderImpl(const std::vector<int>& channels, int width, int out) {
  for (size_t i = 0; i < channels.size(); ++i) {
    lateral.push_back(
        register_module(fmt::format("lateral{}", i),
                        torch::nn::Conv2d(torch::nn::Conv2dOptions(channels[i], width, 1))));
  }
  smooth = register_module("smooth",
                           torch::nn::Conv2d(torch::nn::Conv2dOptions(width, width, 3).padding(1)));
  proj = register_module("proj", torch::nn::Conv2d(torch::nn::Conv2dOptions(width, out, 1)));
}

torch::Tensor DenseDecoderImpl::forward(const std::vector<torch::Tensor>& layers) {
  FLOC_CHECK(layers.size() == lateral.size(), "DenseDecoder: layer count");
  torch::Tensor x = lateral.back()->forward(layers.back());
  for (int i = static_cast<int>(layers.size()) - 2; i >= 0; --i) {
    const auto& l = layers[static_cast<size_t>(i)];
    x = F::interpolate(x, F::InterpolateFuncOptions()
                              .size(std::vector<int64_t>{l.size(2), l.size(3)})
                              .mode(torch::kNearest)) +
        lateral[static_cast<size_t>(i)]->forward(l);
  }
  return proj->forward(torch::relu(smooth->forward(x)));
}

std::vector<int> ResNetLayerChannels(const models::ResNetOptions& t) {
  const int e = t.depth >= 50 ? 4 : 1;
  std::vector<int> c;
  for (int i = 0; i < t.last_layer; ++i) c.push_back(64 * e << i);
  return c;
}

namespace {

class Pri3d final : public PretrainMethod {
 public:
  Pri3d(const Pri3dOptions& p, const MethodSetup& s)
      : p_(p),
        o_(s.options),
        threads_(s.threads),
        decoder_(ResNetLayerChannels(s.options.trunk), 128, p.feature_dim),
        head2d_(p.feature_dim, p.feature_dim),
        points_(6, p.point_hidden, p.feature_dim) {
    const Collection& c = s.collection;
    RequireCapturePoses(c, "pri3d");
    cam_ = LoadCaptureCamera(o_.data.episodes_dir, "pri3d");
    poses_ = c.poses;
    scene_.reserve(c.size());
    for (const ImageMeta& m : c.meta) scene_.push_back(m.scene);
    grids_ = LoadCaptureGrids(o_.data.episodes_dir, c.images, cam_, p_.depth_step, false, threads_,
                              "pri3d");
  }

  std::vector<torch::nn::Module*> Heads() override {
    return {decoder_.get(), head2d_.get(), points_.get()};
  }

  int64_t BeginEpoch(const EpochContext& ctx, std::mt19937_64& /*rng*/) override {
    if (partners_.empty()) FindPartners(ctx.bank_rows);
    view_top1_.Reset();
    point_top1_.Reset();
    return static_cast<int64_t>(ctx.meta.size());
  }

  // Pairs (capture, one of its partners) at positions 2k, 2k + 1; an odd size ends with a
  // lone image that no loss term reads.
  Batch SampleBatch(int size, ShuffledCycle& images, std::mt19937_64& rng) override {
    Batch b;
    while (static_cast<int>(b.items.size()) + 2 <= size) {
      int64_t i = images.Next(rng);
      while (partners_[static_cast<size_t>(i)].empty()) i = images.Next(rng);
      const auto& ps = partners_[static_cast<size_t>(i)];
      std::uniform_int_distribution<size_t> pick(0, ps.size() - 1);
      b.items.push_back(i);
      b.items.push_back(ps[pick(rng)]);
    }
    if (static_cast<int>(b.items.size()) < size) b.items.push_back(images.Next(rng));
    return b;
  }

  torch::Tensor Loss(StyleEncoder& enc, const StepInput& in, std::mt19937_64& rng) override {
    const torch::Tensor x = Normalize(in.images.narrow(0, in.begin, in.size));
    const torch::Tensor dense = decoder_->forward(enc->trunk->ForwardLayers(x));  // [n,C,h,w]
    // The pairs inside this rank's slice.
    std::vector<int64_t> first;
    for (int64_t g = in.begin + in.begin % 2; g + 1 < in.begin + in.size; g += 2)
      first.push_back(g - in.begin);
    const int64_t P = static_cast<int64_t>(first.size());
    if (P == 0) return dense.sum() * 0.0;
    const auto rows = in.bank_rows.accessor<int64_t, 1>();
    const int M = p_.matches, N = p_.points - p_.points % 2;
    torch::Tensor grid_a = torch::zeros({P, 1, M, 2}), grid_b = torch::zeros({P, 1, M, 2});
    torch::Tensor valid = torch::zeros({P, M}, torch::kBool);
    torch::Tensor grid_pa = torch::zeros({P, 1, N / 2, 2}),
                  grid_pb = torch::zeros({P, 1, N / 2, 2});
    torch::Tensor xyz = torch::zeros({P, N, 3});
    auto ga = grid_a.accessor<float, 4>(), gb = grid_b.accessor<float, 4>();
    auto gpa = grid_pa.accessor<float, 4>(), gpb = grid_pb.accessor<float, 4>();
    auto va = valid.accessor<bool, 2>();
    auto pts = xyz.accessor<float, 3>();
    const MatchOptions mo{p_.tol_abs_m, p_.tol_rel, 1};
    for (int64_t k = 0; k < P; ++k) {
      const int64_t g = in.begin + first[static_cast<size_t>(k)];
      const size_t ia = static_cast<size_t>(rows[g]), ib = static_cast<size_t>(rows[g + 1]);
      const DepthGrid &da = grids_[ia], &db = grids_[ib];
      std::vector<Match> m = Correspondences(cam_, poses_[ia], da, poses_[ib], db, mo);
      std::shuffle(m.begin(), m.end(), rng);
      for (int j = 0; j < M && j < static_cast<int>(m.size()); ++j) {
        const int r = m[j].sample / da.cols, c = m[j].sample % da.cols;
        ga[k][0][j][0] = cam_.GridU(da.U(c));
        ga[k][0][j][1] = cam_.GridV(da.V(r));
        gb[k][0][j][0] = cam_.GridU(m[j].u);
        gb[k][0][j][1] = cam_.GridV(m[j].v);
        va[k][j] = true;
      }
      // The pair's cloud in a's camera frame: N / 2 samples with depth from each view.
      const geometry::Pose2 &pa = poses_[ia], &pb = poses_[ib];
      int n = 0;
      for (int view = 0; view < 2; ++view) {
        const DepthGrid& d = view == 0 ? da : db;
        const std::vector<int> have =
            ShuffledSamplesWithDepth(d, rng, "pri3d: a capture without depth in its pair");
        for (int j = 0; j < N / 2; ++j) {
          const int s = have[static_cast<size_t>(j) % have.size()];
          const int r = s / d.cols, c = s % d.cols;
          CameraPoint q = Unproject(cam_, d.U(c), d.V(r), d.depth_m[static_cast<size_t>(s)]);
          if (view == 1) q = MoveToView(q, pb, pa);
          pts[k][n][0] = static_cast<float>(q.fwd / 5.0);
          pts[k][n][1] = static_cast<float>(q.left / 5.0);
          pts[k][n][2] = static_cast<float>(q.up / 5.0);
          auto& grid = view == 0 ? gpa : gpb;
          grid[k][0][j][0] = cam_.GridU(d.U(c));
          grid[k][0][j][1] = cam_.GridV(d.V(r));
          ++n;
        }
      }
    }
    std::vector<int64_t> a_idx(first.begin(), first.end()), b_idx;
    for (int64_t f : first) b_idx.push_back(f + 1);
    const torch::Tensor ia = torch::tensor(a_idx), ib = torch::tensor(b_idx);
    const torch::Tensor fa_map = dense.index_select(0, ia), fb_map = dense.index_select(0, ib);
    const auto gs = F::GridSampleFuncOptions().align_corners(false);
    // [P,C,1,K] -> [P,K,C]
    auto sample = [&](const torch::Tensor& map, const torch::Tensor& grid) {
      return F::grid_sample(map, grid, gs).squeeze(2).transpose(1, 2);
    };
    double top1 = 0, ptop1 = 0;
    torch::Tensor loss =
        PairwiseInfoNce(sample(fa_map, grid_a), sample(fb_map, grid_b), valid, p_.tau, &top1);
    view_top1_.AddRate(top1);
    if (p_.point_weight > 0) {
      const torch::Tensor pix = head2d_->forward(
          torch::cat({sample(fa_map, grid_pa), sample(fb_map, grid_pb)}, 1));  // [P,N,C]
      const torch::Tensor rgb = torch::cat(
          {sample(x.index_select(0, ia), grid_pa), sample(x.index_select(0, ib), grid_pb)},
          1);  // [P,N,3], normalized colours
      const torch::Tensor feat = points_->forward(torch::cat({xyz, rgb.detach()}, 2));
      loss = loss + p_.point_weight * PairwiseInfoNce(pix, feat, torch::ones({P, N}, torch::kBool),
                                                      p_.tau, &ptop1);
      point_top1_.AddRate(ptop1);
    }
    return loss;
  }

  std::vector<std::string> LogColumns() const override { return {"match_top1", "point_top1"}; }
  std::vector<double> EndEpoch(StyleEncoder&, const EpochEnd&, dist::Distributed& dd,
                               std::mt19937_64&) override {
    return {view_top1_.EpochMean(dd), point_top1_.EpochMean(dd)};
  }

 private:
  // partners_[t]: the training rows of t's floor within max_distance_m that see at least
  // min_overlap of t's depth samples (every 4th sample tested).
  void FindPartners(const std::vector<int64_t>& bank_rows) {
    const int64_t n = static_cast<int64_t>(bank_rows.size());
    std::map<int, std::vector<int64_t>> by_scene;
    for (int64_t t = 0; t < n; ++t)
      by_scene[scene_[static_cast<size_t>(bank_rows[t])]].push_back(t);
    partners_.assign(static_cast<size_t>(n), {});
    const MatchOptions mo{p_.tol_abs_m, p_.tol_rel, 4};
    ParallelFor(
        n, threads_,
        [&](int64_t t) {
          const size_t a = static_cast<size_t>(bank_rows[t]);
          int tested = 0;
          for (size_t s = 0; s < grids_[a].depth_m.size(); s += 4)
            tested += grids_[a].depth_m[s] > 0;
          for (int64_t u : by_scene[scene_[a]]) {
            const size_t b = static_cast<size_t>(bank_rows[u]);
            if (u == t || std::hypot(poses_[a].x_m - poses_[b].x_m, poses_[a].y_m - poses_[b].y_m) >
                              p_.max_distance_m)
              continue;
            const auto m = Correspondences(cam_, poses_[a], grids_[a], poses_[b], grids_[b], mo);
            if (tested > 0 && m.size() >= p_.min_overlap * tested)
              partners_[static_cast<size_t>(t)].push_back(u);
          }
        },
        16);
    int64_t with = 0, total = 0;
    for (const auto& ps : partners_) {
      with += !ps.empty();
      total += static_cast<int64_t>(ps.size());
    }
    if (with == 0) {
      throw Error(fmt::format(
          "pri3d: no capture has a partner (another capture of its floor within {} m that sees "
          "{} of its pixels)",
          p_.max_distance_m, p_.min_overlap));
    }
    spdlog::info("pretrain: pri3d pairs: {} of {} captures have a partner ({:.1f} on average)",
                 with, n, static_cast<double>(total) / std::max<int64_t>(1, with));
  }

  Pri3dOptions p_;
  const PretrainOptions& o_;
  int threads_ = 1;
  ViewCamera cam_;
  std::vector<geometry::Pose2> poses_;  // per collection image
  std::vector<int> scene_;
  std::vector<DepthGrid> grids_;
  std::vector<std::vector<int64_t>> partners_;  // per training row
  DenseDecoder decoder_;
  torch::nn::Linear head2d_{nullptr};
  PointNet points_;
  RetrievalTop1 view_top1_, point_top1_;
};

}  // namespace

Pri3dOptions LoadPri3dOptions(const ConfigNode& n) {
  Pri3dOptions o;
  o.tau = n.GetDouble("tau", o.tau, 1e-4, 10.0);
  o.feature_dim = n.GetInt("feature_dim", o.feature_dim, 1, 4096);
  o.matches = n.GetInt("matches", o.matches, 2, 100000);
  o.min_overlap = n.GetDouble("min_overlap", o.min_overlap, 0.0, 1.0);
  o.max_distance_m = n.GetDouble("max_distance_m", o.max_distance_m, 0.0, 1000.0);
  o.tol_abs_m = n.GetDouble("tol_abs_m", o.tol_abs_m, 0.0, 10.0);
  o.tol_rel = n.GetDouble("tol_rel", o.tol_rel, 0.0, 1.0);
  o.depth_step = n.GetInt("depth_step", o.depth_step, 1, 256);
  o.point_weight = n.GetDouble("point_weight", o.point_weight, 0.0, 100.0);
  o.points = n.GetInt("points", o.points, 2, 100000);
  o.point_hidden = n.GetInt("point_hidden", o.point_hidden, 2, 100000);
  n.Finish();
  return o;
}

std::shared_ptr<const MethodSpec> LoadPri3d(const ConfigNode& section,
                                            const PretrainOptions& /*common*/) {
  return std::make_shared<OptionsSpec<Pri3d, Pri3dOptions>>(LoadPri3dOptions(section));
}

}  // namespace floc::pretrain
