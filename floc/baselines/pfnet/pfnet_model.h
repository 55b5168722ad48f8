#pragma once
// PF-net's observation model (Karkus, Hsu, Lee, CoRL 2018), re-implemented in LibTorch from
// the paper and ../shared/docs/BASELINES.md section 3 (no code copied): for each particle a
// local wall-map patch cut at its pose by a spatial transformer, a map CNN on the patch, an
// observation CNN on the 56 x 56 RGB image (once per image), and locally connected joint layers
// that turn both into one log-likelihood per particle.
#include <torch/torch.h>

namespace floc::geometry {
class Floorplan;
}

namespace floc::baselines::pfnet {

struct PfNetOptions {
  int patch_cells = 28;  // side of the local map patch, in coarse-map cells
  double cell_m = 0.16;  // coarse-map cell (PF-net: 0.02 m map, window scaled 8x)
  int image_size = 56;   // observation CNN input side (RGB in [-1, 1])
};

// The global wall map as PF-net reads it: a coarse grid of `cell_m` cells, a cell a wall when
// any map.png pixel inside it blocks (so one-pixel walls survive the 16x reduction of a
// 0.01 m/px map), free cells 2 and walls 0, so that the zero padding of grid_sample outside the
// map acts as a wall, as PF-net's 0..2 map scaling does.
struct CoarseMap {
  torch::Tensor map;  // [1, 1, Hc, Wc] float
  int factor = 1;     // map.png pixels per coarse cell
  double resolution_m_per_px = 0.01;
  int rows = 0, cols = 0;  // map.png size (the world origin is its centre)
};
CoarseMap MakeCoarseMap(const geometry::Floorplan& fp, double cell_m);

// The sampling grid of each particle's patch, for grid_sample (align_corners false) on
// `map.map`: [N, P, P, 2]. particles [N, 3] = (x m, y m, yaw rad) in the world frame. The
// particle sits at the bottom middle of its patch and looks up: patch row r is (P - r - 0.5)
// cells ahead, column c is (c + 0.5 - P/2) cells to the particle's right (the camera's right:
// the world's y axis is the camera's left at yaw 0, as in F3Loc's ray convention).
torch::Tensor PatchGrid(const CoarseMap& map, const torch::Tensor& particles, int patch_cells);
// The patches themselves: [N, 1, P, P].
torch::Tensor LocalMaps(const CoarseMap& map, const torch::Tensor& particles, int patch_cells);

// A 2-D convolution without weight sharing (TensorFlow's LocallyConnected2D, 'same' padding,
// stride 1): one [Cin * k * k, Cout] matrix and bias per output position. LibTorch has none;
// written here as unfold + one batched product over positions.
class LocallyConnected2dImpl : public torch::nn::Module {
 public:
  LocallyConnected2dImpl(int in_channels, int out_channels, int kernel, int height, int width);
  torch::Tensor forward(const torch::Tensor& x);  // [N, Cin, H, W] -> [N, Cout, H, W]
  // The contribution of input channels [first, first + C) alone, without the bias: the layer is
  // linear, so forward(cat(a, b)) = Partial(a, 0) + Partial(b, Ca) + bias. PF-net's joint input
  // is a per-particle map part and a per-image observation part, which this lets the model
  // compute once per image instead of once per particle.
  torch::Tensor Partial(const torch::Tensor& x, int first_channel);
  // bias as [1, Cout, H, W].
  torch::Tensor BiasMap() const;
  // The evaluation's form of Partial: WeightByOffset(first, C) is the weight of input channels
  // [first, first + C) with its rows in (dy, dx, channel) order, made once per batch of
  // particles; PartialByPosition(x, it) is Partial(x, first) as [H * W, N, Cout], position
  // major, by a hand-written window kernel (LibTorch's bmm runs the 196 small products one by
  // one). Equal to Partial up to rounding (pfnet_test); without autograd only.
  torch::Tensor WeightByOffset(int first_channel, int channels) const;
  torch::Tensor PartialByPosition(const torch::Tensor& x, const torch::Tensor& weight_by_offset);
  torch::Tensor weight;  // [H * W, Cin * k * k, Cout]
  torch::Tensor bias;    // [H * W, Cout]
  int kernel() const { return kernel_; }

 private:
  int in_, out_, kernel_, height_, width_;
};
TORCH_MODULE(LocallyConnected2d);

class PfNetObservationModelImpl : public torch::nn::Module {
 public:
  explicit PfNetObservationModelImpl(const PfNetOptions& o = {});
  // images [B, 3, S, S] in [-1, 1] -> features [B, 16, 14, 14] (once per image).
  torch::Tensor ImageFeatures(const torch::Tensor& images);
  // local maps [B * K, 1, P, P] -> features [B * K, 8, 14, 14].
  torch::Tensor MapFeatures(const torch::Tensor& local_maps);
  // The same with map_convs2 merged into one convolution (weight channels-last, bias), as
  // MergedMapConvs2 gives once per forward.
  torch::Tensor MapFeatures(const torch::Tensor& local_maps,
                            const std::pair<torch::Tensor, torch::Tensor>& convs2);
  std::pair<torch::Tensor, torch::Tensor> MergedMapConvs2();
  // The log-likelihood of each of the K particles of each image: [B, K].
  torch::Tensor forward(const torch::Tensor& image_features, const torch::Tensor& local_maps,
                        int64_t particles_per_image);
  const PfNetOptions& options() const { return options_; }

  PfNetOptions options_;
  torch::nn::ModuleList map_convs{nullptr}, map_convs2{nullptr}, obs_convs{nullptr};
  torch::nn::Conv2d obs_conv2{nullptr};
  // TensorFlow's layer_norm: statistics over C x H x W, scale and offset per channel.
  torch::Tensor map_gamma, map_beta, obs_gamma, obs_beta;
  LocallyConnected2d joint3{nullptr}, joint5{nullptr};
  torch::nn::Linear score{nullptr};
};
TORCH_MODULE(PfNetObservationModel);

}  // namespace floc::baselines::pfnet
