#include "pretrain/methods/spa.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/dist/distributed.h"
#include "pretrain/correspondence.h"
#include "pretrain/image_bank.h"
#include "pretrain/methods/ecl.h"
#include "pretrain/methods/pri3d.h"
#include "pretrain/methods/simclr.h"

namespace floc::pretrain {

namespace F = torch::nn::functional;

Rendered VolumeRender(const torch::Tensor& sigma, const torch::Tensor& rgb, const torch::Tensor& t,
                      double far) {
  const int64_t S = t.size(1);
  const torch::Tensor delta =
      torch::cat({t.slice(1, 1) - t.slice(1, 0, S - 1), far - t.slice(1, S - 1)}, 1).clamp_min(0);
  const torch::Tensor alpha = 1 - torch::exp(-sigma * delta);
  // Transmittance before each sample: the exclusive product of (1 - alpha).
  const torch::Tensor trans = torch::cumprod(
      torch::cat({torch::ones({t.size(0), 1}, t.options()), (1 - alpha).slice(1, 0, S - 1)}, 1), 1);
  Rendered r;
  r.weights = alpha * trans;
  r.depth = (r.weights * t).sum(1) + (1 - r.weights.sum(1)) * far;
  r.color = (r.weights.unsqueeze(2) * rgb).sum(1);
  return r;
}

torch::Tensor LiftToPoints(const torch::Tensor& features, const torch::Tensor& grid,
                           const torch::Tensor& seen) {
  const int64_t P = features.size(0), V = features.size(1), C = features.size(2), N = grid.size(2);
  const torch::Tensor s =
      F::grid_sample(features.reshape({P * V, C, features.size(3), features.size(4)}),
                     grid.reshape({P * V, 1, N, 2}),
                     F::GridSampleFuncOptions().align_corners(false))
          .reshape({P, V, C, N});
  const torch::Tensor m = seen.to(torch::kFloat).unsqueeze(2);  // [P,V,1,N]
  const torch::Tensor count = m.sum(1);                         // [P,1,N]
  return torch::cat({(s * m).sum(1) / count.clamp_min(1.0), count / static_cast<double>(V)}, 1);
}

torch::Tensor MaskPatches(const torch::Tensor& x, int patch, double ratio, std::mt19937_64& rng) {
  const int64_t B = x.size(0), H = x.size(2), W = x.size(3);
  const int64_t ph = (H + patch - 1) / patch, pw = (W + patch - 1) / patch, n = ph * pw;
  const int64_t blank = std::llround(ratio * static_cast<double>(n));
  torch::Tensor keep = torch::ones({B, 1, ph, pw});
  auto k = keep.accessor<float, 4>();
  std::vector<int64_t> order(static_cast<size_t>(n));
  for (int64_t b = 0; b < B; ++b) {
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    for (int64_t j = 0; j < blank; ++j) {
      const int64_t p = order[static_cast<size_t>(j)];
      k[b][0][p / pw][p % pw] = 0.0f;
    }
  }
  keep = keep.repeat_interleave(patch, 2).repeat_interleave(patch, 3).slice(2, 0, H).slice(3, 0, W);
  return x * keep;
}

namespace {

class Spa final : public PretrainMethod {
 public:
  Spa(const SpaOptions& o, const MethodSetup& s)
      : a_(o),
        o_(s.options),
        windows_(s.collection, o.window, "spa"),
        decoder_(ResNetLayerChannels(s.options.trunk), 64, o.feature_dim),
        volume_(torch::nn::Conv3d(
                    torch::nn::Conv3dOptions(o.feature_dim + 1, o.volume_hidden, 3).padding(1)),
                torch::nn::ReLU(),
                torch::nn::Conv3d(
                    torch::nn::Conv3dOptions(o.volume_hidden, o.volume_hidden, 3).padding(1)),
                torch::nn::ReLU(),
                torch::nn::Conv3d(torch::nn::Conv3dOptions(o.volume_hidden, 4, 1))) {
    const Collection& c = s.collection;
    cam_ = LoadCaptureCamera(o_.data.episodes_dir, "spa");
    poses_ = c.poses;
    grids_ = LoadCaptureGrids(o_.data.episodes_dir, c.images, cam_, a_.depth_step, false, s.threads,
                              "spa");
    box_ = VoxelBox{a_.voxels_xy,     a_.voxels_xy, a_.voxels_z,
                    a_.half_extent_m, a_.up_min_m,  a_.up_max_m};
    far_ = a_.half_extent_m * std::sqrt(2.0);  // cameras sit at the box's centre
    spdlog::info("pretrain: spa box {}x{}x{} voxels, {:.1f} m across, up {} to {} m", box_.nx,
                 box_.ny, box_.nz, 2 * a_.half_extent_m, a_.up_min_m, a_.up_max_m);
    centres_.reserve(static_cast<size_t>(box_.Count()));
    for (int64_t j = 0; j < box_.Count(); ++j) centres_.push_back(box_.Centre(j));
  }

  std::vector<torch::nn::Module*> Heads() override { return {decoder_.get(), volume_.ptr().get()}; }

  int64_t BeginEpoch(const EpochContext& ctx, std::mt19937_64& rng) override {
    const int64_t images = windows_.Begin(ctx.bank_rows, rng, 1);
    depth_l1_.Reset();
    rgb_l1_.Reset();
    return images;
  }

  Batch SampleBatch(int size, ShuffledCycle& images, std::mt19937_64& rng) override {
    return windows_.Sample(size, images, rng);
  }

  torch::Tensor Loss(StyleEncoder& enc, const StepInput& in, std::mt19937_64& rng) override {
    const int V = a_.window, R = a_.rays, S = a_.samples;
    const torch::Tensor u8 = in.images.narrow(0, in.begin, in.size);
    const torch::Tensor x = MaskPatches(Normalize(u8), a_.mask_patch, a_.mask_ratio, rng);
    const torch::Tensor dense = decoder_->forward(enc->trunk->ForwardLayers(x));  // [n,C,h,w]
    const std::vector<int64_t> first = windows_.FirstsInSlice(in.begin, in.size);
    const int64_t P = static_cast<int64_t>(first.size());
    if (P == 0) return dense.sum() * 0.0;
    const auto rows = in.bank_rows.accessor<int64_t, 1>();
    const int64_t N = box_.Count();
    torch::Tensor lift_grid = torch::zeros({P, V, N, 2});
    torch::Tensor seen = torch::zeros({P, V, N}, torch::kBool);
    torch::Tensor origin = torch::zeros({P, V * R, 3}), dir = torch::zeros({P, V * R, 3});
    torch::Tensor target_depth = torch::zeros({P, V * R});
    torch::Tensor valid = torch::zeros({P, V * R});
    torch::Tensor pixel = torch::zeros({P * V, 1, R, 2});
    auto lg = lift_grid.accessor<float, 4>();
    auto se = seen.accessor<bool, 3>();
    auto og = origin.accessor<float, 3>(), dr = dir.accessor<float, 3>();
    auto td = target_depth.accessor<float, 2>(), va = valid.accessor<float, 2>();
    auto px = pixel.accessor<float, 4>();
    std::vector<int64_t> views;
    for (int64_t k = 0; k < P; ++k) {
      const int64_t f = first[static_cast<size_t>(k)];
      const geometry::Pose2& p0 = poses_[static_cast<size_t>(rows[in.begin + f])];
      for (int v = 0; v < V; ++v) {
        views.push_back(f + v);
        const size_t iv = static_cast<size_t>(rows[in.begin + f + v]);
        const geometry::Pose2& pv = poses_[iv];
        for (int64_t j = 0; j < N; ++j) {
          double u = 0, w = 0;
          if (!Project(cam_, MoveToView(centres_[static_cast<size_t>(j)], p0, pv), &u, &w) ||
              u < -0.5 || u > cam_.width - 0.5 || w < -0.5 || w > cam_.height - 0.5)
            continue;
          lg[k][v][j][0] = cam_.GridU(u);
          lg[k][v][j][1] = cam_.GridV(w);
          se[k][v][j] = true;
        }
        // Rays through depth samples whose surface point lies inside the box.
        const DepthGrid& d = grids_[iv];
        const CameraPoint o = MoveToView({0, 0, 0}, pv, p0);
        int r = 0;
        for (int s : ShuffledSamplesWithDepth(d, rng, "spa: a capture without depth")) {
          if (r == R) break;
          const double u = d.U(s % d.cols), w = d.V(s / d.cols);
          const float depth = d.depth_m[static_cast<size_t>(s)];
          if (!box_.Contains(MoveToView(Unproject(cam_, u, w, depth), pv, p0))) continue;
          const CameraPoint e = MoveToView(Unproject(cam_, u, w, 1.0), pv, p0);
          const int64_t i = static_cast<int64_t>(v) * R + r;
          og[k][i][0] = static_cast<float>(o.fwd);
          og[k][i][1] = static_cast<float>(o.left);
          og[k][i][2] = static_cast<float>(o.up);
          dr[k][i][0] = static_cast<float>(e.fwd - o.fwd);
          dr[k][i][1] = static_cast<float>(e.left - o.left);
          dr[k][i][2] = static_cast<float>(e.up - o.up);
          td[k][i] = depth;
          va[k][i] = 1.0f;
          px[k * V + v][0][r][0] = cam_.GridU(u);
          px[k * V + v][0][r][1] = cam_.GridV(w);
          ++r;
        }
      }
    }
    const torch::Tensor vi = torch::tensor(views);
    const torch::Tensor feats = dense.index_select(0, vi);
    const torch::Tensor lifted =
        LiftToPoints(feats.reshape({P, V, feats.size(1), feats.size(2), feats.size(3)}), lift_grid,
                     seen);  // [P,C+1,N]
    const torch::Tensor out =
        volume_->forward(lifted.reshape({P, lifted.size(1), box_.nz, box_.ny, box_.nx}));
    // Stratified sample depths along every ray (drawn from the step's generator).
    std::uniform_real_distribution<float> jitter(0.0f, 1.0f);
    torch::Tensor t = torch::empty({P, V * R, S});
    {
      float* p = t.data_ptr<float>();
      const double step = (far_ - a_.near_m) / S;
      for (int64_t i = 0; i < t.numel(); ++i)
        p[i] = static_cast<float>(a_.near_m + (i % S + jitter(rng)) * step);
    }
    const torch::Tensor pts =
        origin.unsqueeze(2) + t.unsqueeze(3) * dir.unsqueeze(2);  // [P,VR,S,3]
    const std::array<double, 3> scale = box_.Scale(), shift = box_.Shift();
    const torch::Tensor g =  // VoxelBox::Normalized of every sample, batched
        pts * torch::tensor({scale[0], scale[1], scale[2]}, torch::kFloat) +
        torch::tensor({shift[0], shift[1], shift[2]}, torch::kFloat);
    const torch::Tensor inside = (g.abs() < 1).all(3).to(torch::kFloat);  // [P,VR,S]
    const torch::Tensor raw = F::grid_sample(out, g.reshape({P, 1, 1, V * R * S, 3}),
                                             F::GridSampleFuncOptions().align_corners(false))
                                  .reshape({P, 4, V * R, S});
    const torch::Tensor sigma = a_.density_scale * F::softplus(raw.select(1, 0)) * inside;
    const torch::Tensor rgb = torch::sigmoid(raw.slice(1, 1, 4)).permute({0, 2, 3, 1});
    const Rendered ren = VolumeRender(sigma.reshape({P * V * R, S}), rgb.reshape({P * V * R, S, 3}),
                                      t.reshape({P * V * R, S}), far_);
    // Target colours: the unmasked views at the rays' pixels, 0..1.
    const torch::Tensor colour =
        F::grid_sample(u8.index_select(0, vi).to(torch::kFloat) / 255.0, pixel,
                       F::GridSampleFuncOptions().align_corners(false))  // [PV,3,1,R]
            .squeeze(2)
            .transpose(1, 2)
            .reshape({P * V * R, 3});
    const torch::Tensor m = valid.reshape({P * V * R});
    const torch::Tensor count = m.sum().clamp_min(1.0);
    const torch::Tensor depth_l1 =
        ((ren.depth - target_depth.reshape({-1})).abs() * m).sum() / count;
    const torch::Tensor rgb_l1 = ((ren.color - colour).abs().mean(1) * m).sum() / count;
    depth_l1_.AddRate(depth_l1.item<double>());
    rgb_l1_.AddRate(rgb_l1.item<double>());
    return a_.rgb_weight * rgb_l1 + a_.depth_weight * depth_l1;
  }

  std::vector<std::string> LogColumns() const override { return {"depth_l1", "rgb_l1"}; }
  std::vector<double> EndEpoch(StyleEncoder&, const EpochEnd&, dist::Distributed& dd,
                               std::mt19937_64&) override {
    return {depth_l1_.EpochMean(dd), rgb_l1_.EpochMean(dd)};
  }

 private:
  SpaOptions a_;
  const PretrainOptions& o_;
  ViewCamera cam_;
  VoxelBox box_;
  double far_ = 0;
  std::vector<CameraPoint> centres_;
  std::vector<geometry::Pose2> poses_;  // per collection image
  std::vector<DepthGrid> grids_;
  WindowBatches windows_;
  DenseDecoder decoder_;
  torch::nn::Sequential volume_;
  RetrievalTop1 depth_l1_, rgb_l1_;  // running means of the step values
};

}  // namespace

SpaOptions LoadSpaOptions(const ConfigNode& n) {
  SpaOptions o;
  o.feature_dim = n.GetInt("feature_dim", o.feature_dim, 1, 4096);
  o.volume_hidden = n.GetInt("volume_hidden", o.volume_hidden, 1, 4096);
  o.window = n.GetInt("window", o.window, 2, 64);
  o.voxels_xy = n.GetInt("voxels_xy", o.voxels_xy, 2, 1024);
  o.voxels_z = n.GetInt("voxels_z", o.voxels_z, 2, 1024);
  o.half_extent_m = n.GetDouble("half_extent_m", o.half_extent_m, 0.1, 1000.0);
  o.up_min_m = n.GetDouble("up_min_m", o.up_min_m, -100.0, 100.0);
  o.up_max_m = n.GetDouble("up_max_m", o.up_max_m, -100.0, 100.0);
  o.rays = n.GetInt("rays", o.rays, 1, 100000);
  o.samples = n.GetInt("samples", o.samples, 2, 4096);
  o.near_m = n.GetDouble("near_m", o.near_m, 0.0, 1000.0);
  o.density_scale = n.GetDouble("density_scale", o.density_scale, 1e-3, 1e4);
  o.mask_ratio = n.GetDouble("mask_ratio", o.mask_ratio, 0.0, 1.0);
  o.mask_patch = n.GetInt("mask_patch", o.mask_patch, 1, 4096);
  o.rgb_weight = n.GetDouble("rgb_weight", o.rgb_weight, 0.0, 1000.0);
  o.depth_weight = n.GetDouble("depth_weight", o.depth_weight, 0.0, 1000.0);
  o.depth_step = n.GetInt("depth_step", o.depth_step, 1, 256);
  n.Finish();
  if (!(o.up_min_m < 0 && o.up_max_m > 0)) {
    n.Fail("up_min_m", fmt::format("and up_max_m: [{}, {}] must contain the camera (up 0)",
                                   o.up_min_m, o.up_max_m));
  }
  if (!(o.near_m < o.half_extent_m * std::sqrt(2.0))) {
    n.Fail("near_m", fmt::format("{} is beyond the box's reach ({:.2f} m, from half_extent_m)",
                                 o.near_m, o.half_extent_m * std::sqrt(2.0)));
  }
  return o;
}

std::shared_ptr<const MethodSpec> LoadSpa(const ConfigNode& section,
                                          const PretrainOptions& /*common*/) {
  return std::make_shared<OptionsSpec<Spa, SpaOptions>>(LoadSpaOptions(section));
}

}  // namespace floc::pretrain
