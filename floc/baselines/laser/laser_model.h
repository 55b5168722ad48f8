#pragma once
// LASER's networks (Min et al., CVPR 2022), re-implemented from the paper at CPU scale: the
// PointNet that gives every boundary point its rendering codebook, the image branch (a ResNet
// trunk, mean over rows, image columns averaged into the ring bins inside the field of view, a
// linear map to D) and the refinement head (image ring and rendered ring -> pose correction).
// Deviations, all in the row's label or in BASELINES.md: ResNet-18 for ResNet-50, a narrower
// PointNet (5-64-128-256 point MLP, 320-256-256 head, no input transform), D = 64, G = H = 8 by
// default, no door / window flags.
#include <torch/torch.h>

#include "floc/baselines/laser/laser_render.h"
#include "floc/models/resnet.h"

namespace floc::baselines::laser {

struct LaserOptions {
  RenderOptions render;
  int descriptor_dim = 64;  // D
  int trunk_depth = 18;
  int trunk_last_layer = 4;
  int point_width = 256;  // the PointNet's global feature and head width
};

// x scaled to unit length along its last dimension (descriptors are compared by cosine).
torch::Tensor Unit(const torch::Tensor& x);

class LaserPointNetImpl : public torch::nn::Module {
 public:
  explicit LaserPointNetImpl(const LaserOptions& o);
  // features [N, 5] (PointFeatures) -> codebook [N, G + H, D].
  torch::Tensor forward(const torch::Tensor& features);

 private:
  LaserOptions o_;
  torch::nn::Conv1d c1{nullptr}, c2{nullptr}, c3{nullptr}, h1{nullptr}, h2{nullptr}, h3{nullptr};
  torch::nn::BatchNorm1d n1{nullptr}, n2{nullptr}, n3{nullptr}, n4{nullptr}, n5{nullptr};
};
TORCH_MODULE(LaserPointNet);

class LaserImageBranchImpl : public torch::nn::Module {
 public:
  explicit LaserImageBranchImpl(const LaserOptions& o);
  // images [B, 3, H, W] (ImageNet-normalized), assignment [V, w] (ColumnAssignment at the trunk's
  // output width) -> image rings [B, V, D] (zero in the bins outside the field of view).
  torch::Tensor forward(const torch::Tensor& images, const torch::Tensor& assignment);
  // The trunk's output width for an input width (its stride).
  int64_t OutputColumns(int64_t width, int64_t height);

  models::ResNet trunk{nullptr};
  torch::nn::Linear proj{nullptr};
};
TORCH_MODULE(LaserImageBranch);

class LaserRefinerImpl : public torch::nn::Module {
 public:
  explicit LaserRefinerImpl(const LaserOptions& o);
  // image rings [B, V, D] (mask [V]) and the views rendered at the hypotheses [B, V, D] ->
  // [B, 3]: the correction (dx, dy in the hypothesis' frame, metres; dyaw, radians).
  torch::Tensor forward(const torch::Tensor& image, const torch::Tensor& image_valid,
                        const torch::Tensor& rendered);

 private:
  torch::nn::Conv1d r1{nullptr}, r2{nullptr};
  torch::nn::BatchNorm1d b1{nullptr}, b2{nullptr};
  torch::nn::Linear out{nullptr};
};
TORCH_MODULE(LaserRefiner);

class LaserNetImpl : public torch::nn::Module {
 public:
  explicit LaserNetImpl(const LaserOptions& o);
  const LaserOptions& options() const { return o_; }

  LaserPointNet pointnet{nullptr};
  LaserImageBranch image{nullptr};
  LaserRefiner refiner{nullptr};

 private:
  LaserOptions o_;
};
TORCH_MODULE(LaserNet);

// The pose after a correction: (x, y, yaw) [B, 3] composed with (dx, dy, dyaw) in its frame.
torch::Tensor ApplyCorrection(const torch::Tensor& pose, const torch::Tensor& delta);

// LASER's losses. Distances are 1 - cosine. Per bin (over the bins valid in the image and both
// views) and on the descriptors averaged over those bins, a triplet with swap:
// relu(d(a, p) - min(d(a, n), d(p, n)) + margin), averaged over negatives and bins.
struct TripletTerms {
  torch::Tensor per_bin, averaged;
};
// image [B, V, D] (mask [V]), positive views [B, V, D] (valid [B, V]), negatives [B, Q, V, D]
// (valid [B, Q, V]).
TripletTerms TripletLosses(const torch::Tensor& image, const torch::Tensor& image_valid,
                           const Rings& positive, const Rings& negatives, double margin);
// Refinement: predicted corrections [B, R, 3] against the true ones (the truth in each perturbed
// pose's frame) [B, R, 3]: mean squared translation error + mean absolute wrapped yaw error.
torch::Tensor RefineLoss(const torch::Tensor& predicted, const torch::Tensor& target);

}  // namespace floc::baselines::laser
