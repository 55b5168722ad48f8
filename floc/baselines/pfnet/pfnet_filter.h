#pragma once
// PF-net's differentiable particle filter cell (Karkus et al., CoRL 2018; ../shared/docs/
// BASELINES.md section 3.1): the observation update adds each particle's learned
// log-likelihood to its log-weight, soft resampling keeps gradients through resampling, the
// transition applies odometry in the robot frame plus Gaussian noise, and the loss is the
// squared error of the weighted-mean pose. Batched: B filters of K particles each.
#include <torch/torch.h>

namespace floc::baselines::pfnet {

struct ParticleState {
  torch::Tensor particles;    // [B, K, 3]: x m, y m, yaw rad (world frame)
  torch::Tensor log_weights;  // [B, K], normalized: logsumexp over K is 0
};

// Wraps angles to [-pi, pi) as (a + pi) mod 2pi - pi (geometry::WrapAngle, elementwise).
torch::Tensor WrapAngles(const torch::Tensor& a);

// log w + log-likelihood, renormalized.
ParticleState ObservationUpdate(const ParticleState& s, const torch::Tensor& log_likelihood);

// Soft resampling: K indices drawn from q = alpha w + (1 - alpha) / K, new weights w / q at the
// drawn particles (renormalized), so that the weights stay differentiable in w. alpha = 1 is
// plain resampling (uniform weights after), alpha = 0 draws uniformly and keeps w.
ParticleState SoftResample(const ParticleState& s, double alpha,
                           c10::optional<at::Generator> generator = c10::nullopt);

// Moves every particle by the odometry `odom` [B, 3] (dx, dy forward/left in the robot frame
// of the previous pose, dyaw: geometry::RelativePose(previous, next)), plus Gaussian noise of
// `trans_std_m` per axis (in the robot frame) and `rot_std_rad`. Yaw wrapped.
torch::Tensor Transition(const torch::Tensor& particles, const torch::Tensor& odom,
                         double trans_std_m, double rot_std_rad,
                         c10::optional<at::Generator> generator = c10::nullopt);

// Weighted mean position and circular-mean yaw: [B, 3].
torch::Tensor EstimatePose(const ParticleState& s);

struct PfNetLoss {
  torch::Tensor total, position, orientation;  // scalars
};
// PF-net's loss over a sequence: the mean over steps and batch of |weighted-mean xy - truth|^2
// (m^2) plus orientation_weight (PF-net: 0.36) times the square of the weighted mean of the
// particles' wrapped yaw errors. particles [T, B, K, 3], log_weights [T, B, K], truth [T, B, 3].
PfNetLoss ComputePfNetLoss(const torch::Tensor& particles, const torch::Tensor& log_weights,
                           const torch::Tensor& truth, double orientation_weight = 0.36);

// PF-net's "tracking" initialization: K particles per truth pose [B, 3], Gaussian with
// `std_m` per axis and `std_rad` in yaw, uniform weights.
ParticleState TrackingInit(const torch::Tensor& truth, int64_t K, double std_m, double std_rad,
                           c10::optional<at::Generator> generator = c10::nullopt);

}  // namespace floc::baselines::pfnet
