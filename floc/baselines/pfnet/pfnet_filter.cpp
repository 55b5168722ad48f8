#include "floc/baselines/pfnet/pfnet_filter.h"

#include <fmt/format.h>

#include <cmath>

#include "floc/core/error.h"

namespace floc::baselines::pfnet {

using torch::indexing::Slice;

namespace {

torch::Tensor Normalized(const torch::Tensor& log_w) {
  return log_w - torch::logsumexp(log_w, -1, /*keepdim=*/true);
}

torch::Tensor Randn(at::IntArrayRef size, const torch::TensorOptions& o,
                    const c10::optional<at::Generator>& g) {
  return at::normal(0.0, 1.0, size, g, o);
}

}  // namespace

torch::Tensor WrapAngles(const torch::Tensor& a) {
  return torch::remainder(a + M_PI, 2 * M_PI) - M_PI;
}

ParticleState ObservationUpdate(const ParticleState& s, const torch::Tensor& log_likelihood) {
  FLOC_CHECK(log_likelihood.sizes() == s.log_weights.sizes(),
             "pfnet: one log-likelihood per particle");
  return {s.particles, Normalized(s.log_weights + log_likelihood)};
}

ParticleState SoftResample(const ParticleState& s, double alpha,
                           c10::optional<at::Generator> generator) {
  FLOC_CHECK(alpha >= 0.0 && alpha <= 1.0, fmt::format("pfnet: alpha {} outside [0, 1]", alpha));
  const int64_t B = s.log_weights.size(0), K = s.log_weights.size(1);
  const torch::Tensor w = s.log_weights.exp();
  const torch::Tensor q = alpha * w + (1.0 - alpha) / static_cast<double>(K);
  // The draw itself carries no gradient (as in PF-net); the weights do, through w / q.
  const torch::Tensor idx = torch::multinomial(q.detach(), K, /*replacement=*/true, generator);
  const torch::Tensor particles =
      torch::gather(s.particles, 1, idx.unsqueeze(-1).expand({B, K, 3}));
  const torch::Tensor log_w =
      torch::gather(s.log_weights, 1, idx) - torch::log(torch::gather(q, 1, idx));
  return {particles, Normalized(log_w)};
}

torch::Tensor Transition(const torch::Tensor& particles, const torch::Tensor& odom,
                         double trans_std_m, double rot_std_rad,
                         c10::optional<at::Generator> generator) {
  FLOC_CHECK(particles.dim() == 3 && odom.dim() == 2 && odom.size(0) == particles.size(0),
             "pfnet: particles [B, K, 3] and odometry [B, 3]");
  torch::Tensor dx = odom.index({Slice(), 0}).unsqueeze(1),  // [B, 1]
      dy = odom.index({Slice(), 1}).unsqueeze(1), dyaw = odom.index({Slice(), 2}).unsqueeze(1);
  const auto shape = particles.sizes().slice(0, 2);  // [B, K]
  if (trans_std_m > 0) {
    dx = dx + trans_std_m * Randn(shape, particles.options(), generator);
    dy = dy + trans_std_m * Randn(shape, particles.options(), generator);
  }
  if (rot_std_rad > 0) dyaw = dyaw + rot_std_rad * Randn(shape, particles.options(), generator);
  const torch::Tensor x = particles.index({"...", 0}), y = particles.index({"...", 1}),
                      yaw = particles.index({"...", 2});
  const torch::Tensor c = torch::cos(yaw), s = torch::sin(yaw);
  return torch::stack({x + c * dx - s * dy, y + s * dx + c * dy, WrapAngles(yaw + dyaw)}, -1);
}

torch::Tensor EstimatePose(const ParticleState& s) {
  const torch::Tensor w = s.log_weights.exp();  // [B, K]
  const torch::Tensor x = (w * s.particles.index({"...", 0})).sum(-1);
  const torch::Tensor y = (w * s.particles.index({"...", 1})).sum(-1);
  const torch::Tensor yaw = s.particles.index({"...", 2});
  const torch::Tensor mean_yaw =
      torch::atan2((w * torch::sin(yaw)).sum(-1), (w * torch::cos(yaw)).sum(-1));
  return torch::stack({x, y, mean_yaw}, -1);
}

PfNetLoss ComputePfNetLoss(const torch::Tensor& particles, const torch::Tensor& log_weights,
                           const torch::Tensor& truth, double orientation_weight) {
  FLOC_CHECK(particles.dim() == 4 && log_weights.dim() == 3 && truth.dim() == 3,
             "pfnet: loss wants particles [T, B, K, 3], log_weights [T, B, K], truth [T, B, 3]");
  const torch::Tensor w = log_weights.exp();  // [T, B, K]
  const torch::Tensor mean_xy =
      (w.unsqueeze(-1) * particles.index({"...", Slice(0, 2)})).sum(2);  // [T, B, 2]
  PfNetLoss l;
  l.position = (mean_xy - truth.index({"...", Slice(0, 2)})).pow(2).sum(-1).mean();
  const torch::Tensor yaw_err =
      WrapAngles(particles.index({"...", 2}) - truth.index({"...", 2}).unsqueeze(-1));
  l.orientation = (w * yaw_err).sum(-1).pow(2).mean();
  l.total = l.position + orientation_weight * l.orientation;
  return l;
}

ParticleState TrackingInit(const torch::Tensor& truth, int64_t K, double std_m, double std_rad,
                           c10::optional<at::Generator> generator) {
  FLOC_CHECK(truth.dim() == 2 && truth.size(1) == 3 && K > 0, "pfnet: truth [B, 3], K > 0");
  const int64_t B = truth.size(0);
  const torch::Tensor scale = torch::tensor({std_m, std_m, std_rad}, truth.options());
  torch::Tensor p = truth.unsqueeze(1) + Randn({B, K, 3}, truth.options(), generator) * scale;
  p = torch::cat({p.index({"...", Slice(0, 2)}), WrapAngles(p.index({"...", Slice(2, 3)}))}, -1);
  return {p, torch::full({B, K}, -std::log(static_cast<double>(K)), truth.options())};
}

}  // namespace floc::baselines::pfnet
