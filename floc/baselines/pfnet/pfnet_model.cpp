#include "floc/baselines/pfnet/pfnet_model.h"

#include <ATen/Parallel.h>
#include <fmt/format.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "floc/core/error.h"
#include "floc/geometry/floorplan.h"

namespace floc::baselines::pfnet {

namespace nn = torch::nn;
namespace F = torch::nn::functional;

CoarseMap MakeCoarseMap(const geometry::Floorplan& fp, double cell_m) {
  CoarseMap m;
  m.resolution_m_per_px = fp.resolution_m_per_px();
  m.rows = fp.rows();
  m.cols = fp.cols();
  m.factor = std::max(1, static_cast<int>(std::lround(cell_m / m.resolution_m_per_px)));
  if (std::abs(m.factor * m.resolution_m_per_px - cell_m) > 1e-6 * cell_m) {
    throw Error(
        fmt::format("pfnet: the map cell {} m is not a whole number of map pixels ({} m/px in {})",
                    cell_m, m.resolution_m_per_px, fp.source()));
  }
  // Wall indicator at map resolution, padded with walls to whole cells, then "any wall in the
  // cell" by max pooling.
  std::vector<float> wall(fp.values().size());
  for (size_t i = 0; i < wall.size(); ++i) wall[i] = fp.values()[i] == 255 ? 0.f : 1.f;
  torch::Tensor w = torch::from_blob(wall.data(), {1, 1, m.rows, m.cols}, torch::kFloat).clone();
  const int64_t pad_r = (m.factor - m.rows % m.factor) % m.factor,
                pad_c = (m.factor - m.cols % m.factor) % m.factor;
  if (pad_r || pad_c) w = F::pad(w, F::PadFuncOptions({0, pad_c, 0, pad_r}).value(1.0));
  w = F::max_pool2d(w, F::MaxPool2dFuncOptions(m.factor).stride(m.factor));
  m.map = 2.0 * (1.0 - w);
  return m;
}

torch::Tensor PatchGrid(const CoarseMap& map, const torch::Tensor& particles, int patch_cells) {
  FLOC_CHECK(particles.dim() == 2 && particles.size(1) == 3, "pfnet: particles must be [N, 3]");
  const int64_t P = patch_cells;
  const auto opts = particles.options();
  const double cell_m = map.factor * map.resolution_m_per_px;
  // Patch cell centres in the particle frame: ahead (rows, from the bottom) and to the right.
  const torch::Tensor idx = torch::arange(P, opts) + 0.5;
  const torch::Tensor ahead = ((P - idx) * cell_m).view({1, P, 1});        // by row
  const torch::Tensor right = ((idx - P / 2.0) * cell_m).view({1, 1, P});  // by column
  const torch::Tensor x = particles.index({torch::indexing::Slice(), 0}).view({-1, 1, 1});
  const torch::Tensor y = particles.index({torch::indexing::Slice(), 1}).view({-1, 1, 1});
  const torch::Tensor yaw = particles.index({torch::indexing::Slice(), 2}).view({-1, 1, 1});
  const torch::Tensor c = torch::cos(yaw), s = torch::sin(yaw);
  // Forward (c, s); the right-hand side is forward turned by -90 degrees: (s, -c).
  const torch::Tensor wx = x + ahead * c + right * s, wy = y + ahead * s - right * c;
  // World -> map.png pixel coordinates (origin at the map centre) -> coarse cells -> [-1, 1].
  const double cols_c = std::ceil(static_cast<double>(map.cols) / map.factor),
               rows_c = std::ceil(static_cast<double>(map.rows) / map.factor);
  const torch::Tensor gx = (wx / map.resolution_m_per_px + map.cols / 2.0) / map.factor;
  const torch::Tensor gy = (wy / map.resolution_m_per_px + map.rows / 2.0) / map.factor;
  return torch::stack({gx / cols_c * 2 - 1, gy / rows_c * 2 - 1}, -1);  // [N, P, P, 2]
}

torch::Tensor LocalMaps(const CoarseMap& map, const torch::Tensor& particles, int patch_cells) {
  const torch::Tensor grid = PatchGrid(map, particles, patch_cells);
  const torch::Tensor src = map.map.to(particles.device()).expand({grid.size(0), 1, -1, -1});
  return F::grid_sample(src, grid,
                        F::GridSampleFuncOptions()
                            .mode(torch::kBilinear)
                            .padding_mode(torch::kZeros)
                            .align_corners(false));
}

LocallyConnected2dImpl::LocallyConnected2dImpl(int in_channels, int out_channels, int kernel,
                                               int height, int width)
    : in_(in_channels), out_(out_channels), kernel_(kernel), height_(height), width_(width) {
  FLOC_CHECK(kernel % 2 == 1, "pfnet: locally connected kernels are odd ('same' padding)");
  const int64_t fan_in = static_cast<int64_t>(in_channels) * kernel * kernel;
  const double bound = 1.0 / std::sqrt(static_cast<double>(fan_in));  // as torch's Conv2d
  weight = register_parameter(
      "weight", torch::empty({height * width, fan_in, out_channels}).uniform_(-bound, bound));
  bias = register_parameter("bias",
                            torch::empty({height * width, out_channels}).uniform_(-bound, bound));
}

torch::Tensor LocallyConnected2dImpl::Partial(const torch::Tensor& x, int first_channel) {
  FLOC_CHECK(
      x.dim() == 4 && first_channel + x.size(1) <= in_ && x.size(2) == height_ &&
          x.size(3) == width_,
      fmt::format("pfnet: locally connected layer wants [N, <= {}, {}, {}]", in_, height_, width_));
  const int64_t N = x.size(0), kk = static_cast<int64_t>(kernel_) * kernel_;
  // [N, C * k * k, H * W] -> [H * W, N, C * k * k] x [H * W, C * k * k, Cout]; unfold orders
  // the rows channel-major, so channels [first, first + C) are one block of weight rows.
  const torch::Tensor cols =
      F::unfold(x, F::UnfoldFuncOptions(kernel_).padding(kernel_ / 2)).permute({2, 0, 1});
  const torch::Tensor w = weight.narrow(1, first_channel * kk, x.size(1) * kk);
  return torch::bmm(cols, w).permute({1, 2, 0}).reshape({N, out_, height_, width_});
}

torch::Tensor LocallyConnected2dImpl::WeightByOffset(int first_channel, int channels) const {
  return weight.view({height_ * width_, in_, kernel_, kernel_, out_})
      .narrow(1, first_channel, channels)
      .permute({0, 2, 3, 1, 4})
      .reshape({height_ * width_, kernel_ * kernel_ * channels, out_});
}

namespace {

// out[pos, n, :] = sum over the k x k window and the C channels of xt[row + dy, col + dx, n, c]
// * w[pos, (dy, dx, c), :], for one output position. Written by hand: LibTorch has no locally
// connected layer, and its bmm over 196 positions of [64, 200] x [200, 8] products runs them one
// by one (three selects and an addmm each: 19 % of a PF-net view). Eight outputs are one Eigen
// vector (one AVX2 register) and eight particles share each weight load (measured on the k = 5
// layer of 16 chunks of 64, one thread: 225 ms with a plain loop, 34 ms one particle at a time,
// 13 ms eight).
template <int kOut, int kBlock>
void WindowProductFixed(const float* xt, const float* w, float* out, int64_t row, int64_t col,
                        int64_t padded_cols, int64_t N, int64_t C, int64_t k) {
  using Vec = Eigen::Matrix<float, kOut, 1>;
  for (int64_t n = 0; n < N; n += kBlock) {
    const int64_t block = std::min<int64_t>(kBlock, N - n);
    Vec acc[kBlock];
    for (auto& a : acc) a.setZero();
    for (int64_t dy = 0; dy < k; ++dy) {
      for (int64_t dx = 0; dx < k; ++dx) {
        const float* x = xt + (((row + dy) * padded_cols + col + dx) * N + n) * C;
        const float* wr = w + (dy * k + dx) * C * kOut;
        for (int64_t c = 0; c < C; ++c) {
          const Eigen::Map<const Vec> wc(wr + c * kOut);
          if (block == kBlock) {
            for (int b = 0; b < kBlock; ++b) acc[b].noalias() += x[b * C + c] * wc;
          } else {
            for (int64_t b = 0; b < block; ++b) acc[b].noalias() += x[b * C + c] * wc;
          }
        }
      }
    }
    for (int64_t b = 0; b < block; ++b) Eigen::Map<Vec>(out + (n + b) * kOut) = acc[b];
  }
}

// The same for any number of outputs, plainly.
void WindowProductAny(const float* xt, const float* w, float* out, int64_t row, int64_t col,
                      int64_t padded_cols, int64_t N, int64_t C, int64_t k, int64_t O) {
  for (int64_t n = 0; n < N; ++n) {
    float* acc = out + n * O;
    std::fill_n(acc, O, 0.f);
    for (int64_t dy = 0; dy < k; ++dy) {
      for (int64_t dx = 0; dx < k; ++dx) {
        const float* x = xt + (((row + dy) * padded_cols + col + dx) * N + n) * C;
        const float* wr = w + (dy * k + dx) * C * O;
        for (int64_t c = 0; c < C; ++c) {
          for (int64_t o = 0; o < O; ++o) acc[o] += x[c] * wr[c * O + o];
        }
      }
    }
  }
}

}  // namespace

torch::Tensor LocallyConnected2dImpl::PartialByPosition(const torch::Tensor& x,
                                                        const torch::Tensor& weight_by_offset) {
  const int64_t N = x.size(0), C = x.size(1), p = kernel_ / 2, k = kernel_;
  FLOC_CHECK(x.dim() == 4 && x.size(2) == height_ && x.size(3) == width_ &&
                 x.scalar_type() == torch::kFloat && weight_by_offset.size(1) == k * k * C &&
                 !torch::GradMode::is_enabled(),
             "pfnet: PartialByPosition wants float [N, C, H, W], WeightByOffset(first, C) and no "
             "autograd");
  // Zero-padded input with the particles and channels innermost, [H + 2p, W + 2p, N, C], so
  // that each position's window is read in runs of C floats. (unfold's [N, C k k, H * W] needed
  // a transposing copy that took 16 of 72 ms per 64 particles.)
  const torch::Tensor xt =
      F::pad(x, F::PadFuncOptions({p, p, p, p})).permute({2, 3, 0, 1}).contiguous();
  const torch::Tensor w = weight_by_offset.contiguous();
  const int64_t positions = static_cast<int64_t>(height_) * width_, O = out_;
  torch::Tensor out = torch::empty({positions, N, O}, x.options());
  const float* xp = xt.data_ptr<float>();
  const float* wp = w.data_ptr<float>();
  float* op = out.data_ptr<float>();
  const int64_t padded_cols = width_ + 2 * p;
  at::parallel_for(0, positions, 1, [&](int64_t begin, int64_t end) {
    for (int64_t pos = begin; pos < end; ++pos) {
      const int64_t row = pos / width_, col = pos % width_;
      const float* wpos = wp + pos * k * k * C * O;
      float* opos = op + pos * N * O;
      if (O == 8) {
        WindowProductFixed<8, 8>(xp, wpos, opos, row, col, padded_cols, N, C, k);
      } else {
        WindowProductAny(xp, wpos, opos, row, col, padded_cols, N, C, k, O);
      }
    }
  });
  return out;  // [H * W, N, Cout]
}

torch::Tensor LocallyConnected2dImpl::BiasMap() const {
  return bias.t().reshape({1, out_, height_, width_});
}

torch::Tensor LocallyConnected2dImpl::forward(const torch::Tensor& x) {
  FLOC_CHECK(x.size(1) == in_,
             fmt::format("pfnet: locally connected layer wants {} channels", in_));
  return Partial(x, 0) + BiasMap();
}

namespace {

nn::Conv2d Conv(int in, int out, int kernel, int dilation = 1) {
  return nn::Conv2d(
      nn::Conv2dOptions(in, out, kernel).padding(dilation * (kernel / 2)).dilation(dilation));
}

torch::Tensor RunAll(nn::ModuleList& convs, const torch::Tensor& x) {
  std::vector<torch::Tensor> outs;
  for (const auto& m : *convs) outs.push_back(m->as<nn::Conv2d>()->forward(x));
  return torch::cat(outs, 1);
}

// TensorFlow's layer_norm (statistics over C x H x W, scale and offset per channel) with its
// affine part inside LibTorch's kernel: the per-channel parameters expanded to [C, H, W] make it
// one pass over x instead of three (measured with PyTorch 1.13's ATen, the same kernels: 2.8
// against 21 ms on [64, 64, 28, 28], one thread).
torch::Tensor LayerNorm(const torch::Tensor& x, const torch::Tensor& gamma,
                        const torch::Tensor& beta) {
  const std::vector<int64_t> shape = {x.size(1), x.size(2), x.size(3)};
  return F::layer_norm(x, F::LayerNormFuncOptions(shape)
                              .weight(gamma.view({-1, 1, 1}).expand(shape).contiguous())
                              .bias(beta.view({-1, 1, 1}).expand(shape).contiguous())
                              .eps(1e-5));
}

// relu, the result in channels-last layout: LibTorch 1.13's CPU max pooling is vectorized for
// that layout only (measured as above: 3.2 against 25 ms on [64, 64, 28, 28], one thread, plus
// 4 ms for the conversion), and the convolution after it keeps the layout.
torch::Tensor ReluChannelsLast(const torch::Tensor& x) {
  if (torch::GradMode::is_enabled()) {
    return torch::relu(x).contiguous(torch::MemoryFormat::ChannelsLast);
  }
  // Without autograd one pass does both (out= variants have no gradient).
  torch::Tensor out = torch::empty_like(x, x.options(), torch::MemoryFormat::ChannelsLast);
  return torch::clamp_min_out(out, x, 0);
}

torch::Tensor MaxPool(const torch::Tensor& x, int kernel, int stride) {
  return F::max_pool2d(x, F::MaxPool2dFuncOptions(kernel).stride(stride).padding(kernel / 2));
}

}  // namespace

PfNetObservationModelImpl::PfNetObservationModelImpl(const PfNetOptions& o) : options_(o) {
  FLOC_CHECK(o.patch_cells == 28 && o.image_size == 56,
             "pfnet: the network is built for 28 x 28 map patches and 56 x 56 images");
  map_convs =
      register_module("map_convs", nn::ModuleList(Conv(1, 24, 3), Conv(1, 16, 5), Conv(1, 8, 7),
                                                  Conv(1, 8, 7, 2), Conv(1, 8, 7, 3)));
  map_convs2 = register_module("map_convs2", nn::ModuleList(Conv(64, 4, 3), Conv(64, 4, 5)));
  obs_convs = register_module("obs_convs", nn::ModuleList(Conv(3, 128, 3), Conv(3, 128, 5),
                                                          Conv(3, 64, 5, 2), Conv(3, 64, 5, 4)));
  obs_conv2 = register_module("obs_conv2", Conv(384, 16, 3));
  map_gamma = register_parameter("map_gamma", torch::ones({64}));
  map_beta = register_parameter("map_beta", torch::zeros({64}));
  obs_gamma = register_parameter("obs_gamma", torch::ones({384}));
  obs_beta = register_parameter("obs_beta", torch::zeros({384}));
  joint3 = register_module("joint3", LocallyConnected2d(24, 8, 3, 14, 14));
  joint5 = register_module("joint5", LocallyConnected2d(24, 8, 5, 14, 14));
  score = register_module("score", nn::Linear(16 * 5 * 5, 1));
}

torch::Tensor PfNetObservationModelImpl::ImageFeatures(const torch::Tensor& images) {
  FLOC_CHECK(images.dim() == 4 && images.size(1) == 3 && images.size(2) == options_.image_size &&
                 images.size(3) == options_.image_size,
             "pfnet: images must be [B, 3, 56, 56]");
  torch::Tensor x = RunAll(obs_convs, images).contiguous(torch::MemoryFormat::ChannelsLast);
  x = MaxPool(x, 3, 2).contiguous();  // [B, 384, 28, 28]
  x = torch::relu(LayerNorm(x, obs_gamma, obs_beta));
  return torch::relu(MaxPool(obs_conv2->forward(x), 3, 2));  // [B, 16, 14, 14]
}

torch::Tensor PfNetObservationModelImpl::MapFeatures(const torch::Tensor& local_maps) {
  return MapFeatures(local_maps, MergedMapConvs2());
}

std::pair<torch::Tensor, torch::Tensor> PfNetObservationModelImpl::MergedMapConvs2() {
  // The 3 x 3 kernels padded with zeros to 5 x 5 ('same' padding 2 then gives the same sums):
  // one convolution of 8 outputs instead of two of 4 (measured as for LayerNorm, 64 particles:
  // 10.9 against 13.1 ms on one thread, 5.2 against 7.5 ms on two).
  const nn::Conv2dImpl *c3 = map_convs2[0]->as<nn::Conv2d>(), *c5 = map_convs2[1]->as<nn::Conv2d>();
  FLOC_CHECK(c3->options.kernel_size()->at(0) == 3 && c5->options.kernel_size()->at(0) == 5,
             "pfnet: map_convs2 are a 3 x 3 and a 5 x 5 convolution");
  const torch::Tensor w =
      torch::cat({F::pad(c3->weight, F::PadFuncOptions({1, 1, 1, 1})), c5->weight}, 0);
  return {w.contiguous(torch::MemoryFormat::ChannelsLast), torch::cat({c3->bias, c5->bias})};
}

torch::Tensor PfNetObservationModelImpl::MapFeatures(
    const torch::Tensor& local_maps, const std::pair<torch::Tensor, torch::Tensor>& convs2) {
  torch::Tensor x = LayerNorm(RunAll(map_convs, local_maps), map_gamma, map_beta);
  x = MaxPool(ReluChannelsLast(x), 3, 2);  // [N, 64, 14, 14], channels last
  return torch::relu(
             F::conv2d(x, convs2.first, F::Conv2dFuncOptions().bias(convs2.second).padding(2)))
      .contiguous();  // [N, 8, 14, 14]
}

torch::Tensor PfNetObservationModelImpl::forward(const torch::Tensor& image_features,
                                                 const torch::Tensor& local_maps,
                                                 int64_t particles_per_image) {
  const int64_t B = image_features.size(0), K = particles_per_image, N = B * K;
  FLOC_CHECK(
      local_maps.size(0) == N,
      fmt::format("pfnet: {} local maps for {} images of {} particles", local_maps.size(0), B, K));
  // The joint layers on cat(map, observation) per particle, by linearity: the map part per
  // particle plus the observation part once per image (and the bias).
  const torch::Tensor obs3 = joint3->Partial(image_features, 8) + joint3->BiasMap();
  const torch::Tensor obs5 = joint5->Partial(image_features, 8) + joint5->BiasMap();
  const std::pair<torch::Tensor, torch::Tensor> convs2 = MergedMapConvs2();
  if (torch::GradMode::is_enabled()) {
    // Training: one pass over all particles, the joint layers by unfold and bmm (the window
    // kernel below has no gradient).
    const torch::Tensor map_feat = MapFeatures(local_maps, convs2);  // [N, 8, 14, 14]
    const torch::Tensor image = torch::arange(N, torch::kLong).div(K, "floor");
    torch::Tensor x =
        torch::relu(torch::cat({joint3->Partial(map_feat, 0) + obs3.index_select(0, image),
                                joint5->Partial(map_feat, 0) + obs5.index_select(0, image)},
                               1));
    x = MaxPool(x, 3, 3);  // [N, 16, 5, 5]
    return score->forward(x.flatten(1)).view({B, K});
  }
  // Evaluation: the joint layers position by position ([14 * 14, n, 16]) and the particles in
  // chunks whose activations (64 x 28 x 28 floats each) stay in cache: the K = 1000 evaluation
  // is bound by memory traffic, not arithmetic. The scores are those of the training path
  // (pfnet_test).
  const torch::Tensor w3 = joint3->WeightByOffset(0, 8), w5 = joint5->WeightByOffset(0, 8);
  const torch::Tensor obs = torch::cat({obs3, obs5}, 1).flatten(2).permute({2, 0, 1}).contiguous();
  const int64_t H = obs3.size(2), W = obs3.size(3);
  auto score_rows = [&](int64_t a, int64_t n) {
    const torch::Tensor map_feat = MapFeatures(local_maps.narrow(0, a, n), convs2);
    const torch::Tensor image = torch::arange(a, a + n, torch::kLong).div(K, "floor");
    const torch::Tensor z =
        torch::cat(
            {joint3->PartialByPosition(map_feat, w3), joint5->PartialByPosition(map_feat, w5)}, 2) +
        obs.index_select(1, image);  // [H * W, n, 16]
    const torch::Tensor x = ReluChannelsLast(z.view({H, W, n, -1}).permute({2, 3, 0, 1}));
    return score->forward(MaxPool(x, 3, 3).flatten(1)).view({n});  // [n, 16, 5, 5] -> [n]
  };
  constexpr int64_t kChunk = 64;
  std::vector<torch::Tensor> parts;
  for (int64_t a = 0; a < N; a += kChunk) parts.push_back(score_rows(a, std::min(kChunk, N - a)));
  return torch::cat(parts).view({B, K});
}

}  // namespace floc::baselines::pfnet
