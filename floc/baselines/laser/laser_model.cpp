#include "floc/baselines/laser/laser_model.h"

#include <cmath>

namespace floc::baselines::laser {

namespace F = torch::nn::functional;

namespace {

torch::nn::Conv1d Pointwise(int64_t in, int64_t out) {
  return torch::nn::Conv1d(torch::nn::Conv1dOptions(in, out, 1));
}

torch::nn::Conv1d Circular3(int64_t in, int64_t out) {
  return torch::nn::Conv1d(
      torch::nn::Conv1dOptions(in, out, 3).padding(1).padding_mode(torch::kCircular));
}

torch::Tensor Wrap(const torch::Tensor& a) { return torch::remainder(a + M_PI, 2 * M_PI) - M_PI; }

}  // namespace

torch::Tensor Unit(const torch::Tensor& x) {
  return F::normalize(x, F::NormalizeFuncOptions().dim(-1).eps(1e-8));
}

LaserPointNetImpl::LaserPointNetImpl(const LaserOptions& o) : o_(o) {
  const int64_t W = o.point_width, C = o.render.angle_codes + o.render.distance_codes;
  c1 = register_module("c1", Pointwise(5, 64));
  c2 = register_module("c2", Pointwise(64, 128));
  c3 = register_module("c3", Pointwise(128, W));
  h1 = register_module("h1", Pointwise(64 + W, W));
  h2 = register_module("h2", Pointwise(W, W));
  h3 = register_module("h3", Pointwise(W, C * o.descriptor_dim));
  n1 = register_module("n1", torch::nn::BatchNorm1d(64));
  n2 = register_module("n2", torch::nn::BatchNorm1d(128));
  n3 = register_module("n3", torch::nn::BatchNorm1d(W));
  n4 = register_module("n4", torch::nn::BatchNorm1d(W));
  n5 = register_module("n5", torch::nn::BatchNorm1d(W));
}

torch::Tensor LaserPointNetImpl::forward(const torch::Tensor& features) {
  const int64_t N = features.size(0), C = o_.render.angle_codes + o_.render.distance_codes;
  const torch::Tensor x = features.t().unsqueeze(0);  // [1, 5, N]
  const torch::Tensor local = torch::relu(n1(c1(x)));
  torch::Tensor g = torch::relu(n2(c2(local)));
  g = torch::relu(n3(c3(g)));
  g = std::get<0>(g.max(2, /*keepdim=*/true)).expand({1, g.size(1), N});
  torch::Tensor h = torch::cat({local, g}, 1);
  h = torch::relu(n4(h1(h)));
  h = torch::relu(n5(h2(h)));
  h = h3(h);  // [1, C D, N]
  return h.squeeze(0).t().reshape({N, C, o_.descriptor_dim});
}

LaserImageBranchImpl::LaserImageBranchImpl(const LaserOptions& o) {
  models::ResNetOptions r;
  r.depth = o.trunk_depth;
  r.last_layer = o.trunk_last_layer;
  trunk = register_module("trunk", models::ResNet(r));
  proj = register_module("proj", torch::nn::Linear(trunk->OutChannels(), o.descriptor_dim));
}

int64_t LaserImageBranchImpl::OutputColumns(int64_t width, int64_t /*height*/) {
  // conv1 (7 x 7, stride 2, padding 3), max-pool (3 x 3, stride 2, padding 1) and one stride-2
  // 3 x 3 convolution per layer after layer1: each maps w to (w - 1) / 2 + 1.
  int64_t w = width;
  const int halvings = 2 + (trunk->options().last_layer - 1);
  for (int i = 0; i < halvings; ++i) w = (w - 1) / 2 + 1;
  return w;
}

torch::Tensor LaserImageBranchImpl::forward(const torch::Tensor& images,
                                            const torch::Tensor& assignment) {
  const torch::Tensor cols = trunk->forward(images).mean(2);               // [B, C, w]
  const torch::Tensor bins = cols.matmul(assignment.t()).transpose(1, 2);  // [B, V, C]
  const torch::Tensor inside = (assignment.sum(1) > 0).to(torch::kFloat).view({1, -1, 1});
  return proj(bins) * inside;
}

LaserRefinerImpl::LaserRefinerImpl(const LaserOptions& o) {
  const int64_t D = o.descriptor_dim;
  r1 = register_module("r1", Circular3(2 * D, D));
  r2 = register_module("r2", Circular3(D, D));
  b1 = register_module("b1", torch::nn::BatchNorm1d(D));
  b2 = register_module("b2", torch::nn::BatchNorm1d(D));
  out = register_module("out", torch::nn::Linear(D, 3));
}

torch::Tensor LaserRefinerImpl::forward(const torch::Tensor& image,
                                        const torch::Tensor& image_valid,
                                        const torch::Tensor& rendered) {
  torch::Tensor x = torch::cat({Unit(image), Unit(rendered)}, -1).transpose(1, 2);  // [B, 2D, V]
  x = torch::relu(b1(r1(x)));
  x = torch::relu(b2(r2(x)));
  const torch::Tensor m = image_valid.to(torch::kFloat).view({1, 1, -1});
  const torch::Tensor pooled = (x * m).sum(2) / m.sum().clamp_min(1.0);
  return out(pooled);
}

LaserNetImpl::LaserNetImpl(const LaserOptions& o) : o_(o) {
  pointnet = register_module("pointnet", LaserPointNet(o));
  image = register_module("image", LaserImageBranch(o));
  refiner = register_module("refiner", LaserRefiner(o));
}

torch::Tensor ApplyCorrection(const torch::Tensor& pose, const torch::Tensor& delta) {
  const torch::Tensor yaw = pose.select(-1, 2), c = torch::cos(yaw), s = torch::sin(yaw);
  const torch::Tensor dx = delta.select(-1, 0), dy = delta.select(-1, 1);
  return torch::stack({pose.select(-1, 0) + c * dx - s * dy, pose.select(-1, 1) + s * dx + c * dy,
                       Wrap(yaw + delta.select(-1, 2))},
                      -1);
}

TripletTerms TripletLosses(const torch::Tensor& image, const torch::Tensor& image_valid,
                           const Rings& positive, const Rings& negatives, double margin) {
  const torch::Tensor a = Unit(image), p = Unit(positive.descriptors),
                      n = Unit(negatives.descriptors);  // [B,V,D] [B,V,D] [B,Q,V,D]
  const torch::Tensor m =
      (image_valid.view({1, 1, -1}) & positive.valid.unsqueeze(1) & negatives.valid)
          .to(torch::kFloat);                                   // [B, Q, V]
  const torch::Tensor d_ap = 1 - (a * p).sum(-1);               // [B, V]
  const torch::Tensor d_an = 1 - (a.unsqueeze(1) * n).sum(-1);  // [B, Q, V]
  const torch::Tensor d_pn = 1 - (p.unsqueeze(1) * n).sum(-1);
  const torch::Tensor per_bin_terms =
      torch::relu(d_ap.unsqueeze(1) - torch::min(d_an, d_pn) + margin) * m;
  const torch::Tensor per_bin = per_bin_terms.sum() / m.sum().clamp_min(1.0);
  // Averaged over the bins shared by each triplet.
  const torch::Tensor cnt = m.sum(-1, /*keepdim=*/true).clamp_min(1.0);  // [B, Q, 1]
  auto avg = [&](const torch::Tensor& x) { return Unit((x * m.unsqueeze(-1)).sum(2) / cnt); };
  const torch::Tensor aa = avg(a.unsqueeze(1).expand_as(n)), pa = avg(p.unsqueeze(1).expand_as(n)),
                      na = avg(n);                              // [B, Q, D]
  const torch::Tensor any = (m.sum(-1) > 0).to(torch::kFloat);  // [B, Q]
  const torch::Tensor t =
      torch::relu((1 - (aa * pa).sum(-1)) -
                  torch::min(1 - (aa * na).sum(-1), 1 - (pa * na).sum(-1)) + margin) *
      any;
  return {per_bin, t.sum() / any.sum().clamp_min(1.0)};
}

torch::Tensor RefineLoss(const torch::Tensor& predicted, const torch::Tensor& target) {
  const torch::Tensor dt = predicted.slice(-1, 0, 2) - target.slice(-1, 0, 2);
  return (dt * dt).sum(-1).mean() +
         Wrap(predicted.select(-1, 2) - target.select(-1, 2)).abs().mean();
}

}  // namespace floc::baselines::laser
