#include "filters/mcl.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "floc/core/config.h"
#include "floc/core/error.h"

namespace floc::filters {

MclOptions LoadMclOptions(const ConfigNode& node) {
  MclOptions o;
  o.num_particles = node.GetInt("num_particles", o.num_particles, 1, 100000000);
  o.motion_noise_xy_m = node.GetDouble("motion_noise_xy_m", o.motion_noise_xy_m, 0.0, 10.0);
  o.motion_noise_yaw_rad =
      node.GetDouble("motion_noise_yaw_rad", o.motion_noise_yaw_rad, 0.0, 10.0);
  o.resample_min_ess = node.GetDouble("resample_min_ess", o.resample_min_ess, 0.0, 1.0);
  o.estimate_radius_m = node.GetDouble("estimate_radius_m", o.estimate_radius_m, 0.0, 1000.0);
  o.seed = static_cast<uint64_t>(node.Get<int64_t>("seed", 0));
  node.Finish();
  return o;
}

MonteCarloLocalizer::MonteCarloLocalizer(int rows, int cols, int orientations, double cell_size_m,
                                         std::vector<uint8_t> free_cells, MclOptions options)
    : rows_(rows),
      cols_(cols),
      orientations_(orientations),
      cell_size_m_(cell_size_m),
      free_cells_(std::move(free_cells)),
      options_(options),
      rng_(options.seed) {
  if (free_cells_.size() != static_cast<size_t>(rows) * cols) {
    throw Error("mcl: free-cell mask does not match the grid");
  }
  for (size_t i = 0; i < free_cells_.size(); ++i) {
    if (free_cells_[i]) free_index_.push_back(static_cast<int>(i));
  }
  if (free_index_.empty()) throw Error("mcl: the map has no free cell to place particles in");
  InitUniform();
}

void MonteCarloLocalizer::InitUniform() {
  std::uniform_int_distribution<size_t> pick(0, free_index_.size() - 1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  particles_.resize(options_.num_particles);
  for (auto& p : particles_) {
    const int cell = free_index_[pick(rng_)];
    // Cell (r, c) is the map pixel at its corner; spread particles within +-0.5 cell of it.
    p.x_cell = cell % cols_ + u(rng_) - 0.5;
    p.y_cell = cell / cols_ + u(rng_) - 0.5;
    p.yaw_rad = u(rng_) * 2 * M_PI;
    p.weight = 1.0 / options_.num_particles;
  }
}

double MonteCarloLocalizer::Lookup(const LikelihoodVolume& l, const Particle& p) const {
  const double x = std::clamp(p.x_cell, 0.0, cols_ - 1.0),
               y = std::clamp(p.y_cell, 0.0, rows_ - 1.0);
  double a = std::fmod(p.yaw_rad, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  const double ob = a / (2 * M_PI) * orientations_;
  const int x0 = std::min(static_cast<int>(x), cols_ - 1),
            y0 = std::min(static_cast<int>(y), rows_ - 1);
  const int x1 = std::min(x0 + 1, cols_ - 1), y1 = std::min(y0 + 1, rows_ - 1);
  const int o0 = static_cast<int>(ob) % orientations_, o1 = (o0 + 1) % orientations_;
  const double fx = x - x0, fy = y - y0, fo = ob - std::floor(ob);
  auto at = [&](int yy, int xx, int oo) {
    return static_cast<double>(l.prob[(static_cast<size_t>(yy) * cols_ + xx) * orientations_ + oo]);
  };
  double v = 0;
  for (int dy = 0; dy < 2; ++dy)
    for (int dx = 0; dx < 2; ++dx)
      for (int d_o = 0; d_o < 2; ++d_o) {
        const double w = (dy ? fy : 1 - fy) * (dx ? fx : 1 - fx) * (d_o ? fo : 1 - fo);
        if (w > 0) v += w * at(dy ? y1 : y0, dx ? x1 : x0, d_o ? o1 : o0);
      }
  return v;
}

void MonteCarloLocalizer::Update(const LikelihoodVolume& l) {
  if (l.rows != rows_ || l.cols != cols_ || l.orientations != orientations_) {
    throw Error("mcl: likelihood volume does not match the particle grid");
  }
  double sum = 0;
  for (auto& p : particles_) {
    const bool inside =
        p.x_cell >= -0.5 && p.y_cell >= -0.5 && p.x_cell <= cols_ - 0.5 && p.y_cell <= rows_ - 0.5;
    p.weight *= inside ? Lookup(l, p) : 0.0;
    sum += p.weight;
  }
  if (!(sum > 0) || !std::isfinite(sum)) {
    // Every particle left the map or the likelihood is zero there: start over, as MCL's
    // kidnapped-robot recovery does; counted so that callers can report it.
    ++reinitializations_;
    InitUniform();
    return;
  }
  double sq = 0;
  for (auto& p : particles_) {
    p.weight /= sum;
    sq += p.weight * p.weight;
  }
  const double ess = 1.0 / sq;
  if (ess < options_.resample_min_ess * particles_.size()) Resample();
}

void MonteCarloLocalizer::Resample() {
  // Low-variance (systematic) resampling: one random offset, N evenly spaced pointers.
  const size_t n = particles_.size();
  scratch_.resize(n);
  std::uniform_real_distribution<double> u(0.0, 1.0 / n);
  const double r = u(rng_);
  double c = particles_[0].weight;
  size_t i = 0;
  for (size_t m = 0; m < n; ++m) {
    const double target = r + static_cast<double>(m) / n;
    while (target > c && i + 1 < n) c += particles_[++i].weight;
    scratch_[m] = particles_[i];
    scratch_[m].weight = 1.0 / n;
  }
  particles_.swap(scratch_);
}

void MonteCarloLocalizer::Predict(const geometry::Pose2& m) {
  std::normal_distribution<double> nxy(0.0, options_.motion_noise_xy_m);
  std::normal_distribution<double> nyaw(0.0, options_.motion_noise_yaw_rad);
  for (auto& p : particles_) {
    const double dx = m.x_m + (options_.motion_noise_xy_m > 0 ? nxy(rng_) : 0.0);
    const double dy = m.y_m + (options_.motion_noise_xy_m > 0 ? nxy(rng_) : 0.0);
    const double c = std::cos(p.yaw_rad), s = std::sin(p.yaw_rad);
    p.x_cell += (c * dx - s * dy) / cell_size_m_;
    p.y_cell += (s * dx + c * dy) / cell_size_m_;
    p.yaw_rad += m.yaw_rad + (options_.motion_noise_yaw_rad > 0 ? nyaw(rng_) : 0.0);
  }
}

CellPose MonteCarloLocalizer::Estimate() const {
  size_t best = 0;
  for (size_t i = 1; i < particles_.size(); ++i) {
    if (particles_[i].weight > particles_[best].weight) best = i;
  }
  const Particle& b = particles_[best];
  const double r_cells = options_.estimate_radius_m / cell_size_m_;
  double sw = 0, sx = 0, sy = 0, sc = 0, ss = 0;
  for (const auto& p : particles_) {
    const double dx = p.x_cell - b.x_cell, dy = p.y_cell - b.y_cell;
    if (dx * dx + dy * dy > r_cells * r_cells) continue;
    sw += p.weight;
    sx += p.weight * p.x_cell;
    sy += p.weight * p.y_cell;
    sc += p.weight * std::cos(p.yaw_rad);
    ss += p.weight * std::sin(p.yaw_rad);
  }
  CellPose e;
  e.x_cell = sx / sw;
  e.y_cell = sy / sw;
  double yaw = std::atan2(ss, sc);
  if (yaw < 0) yaw += 2 * M_PI;
  e.yaw_rad = yaw;
  e.score = static_cast<float>(sw);
  return e;
}

}  // namespace floc::filters
