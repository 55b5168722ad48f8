#pragma once
// Monte Carlo localization (Dellaert et al. 1999), the MCL baseline row: particles over free
// space, weighted by the same ray likelihood as the histogram filter (the likelihood volume is
// looked up at the particle's cell and orientation bin, trilinearly interpolated), motion with
// Gaussian noise, low-variance resampling. Deterministic for a given seed.
#include <cstdint>
#include <random>
#include <vector>

#include "filters/likelihood.h"
#include "floc/geometry/pose.h"

namespace floc {
class ConfigNode;
}

namespace floc::filters {

struct MclOptions {
  int num_particles = 10000;
  double motion_noise_xy_m = 0.05;     // std-dev added to each translation, per step
  double motion_noise_yaw_rad = 0.05;  // std-dev added to each rotation, per step
  double resample_min_ess = 0.5;       // resample when ESS / N falls below this
  double estimate_radius_m = 0.5;  // estimate: weighted mean of particles this close to the best
  uint64_t seed = 0;
};
MclOptions LoadMclOptions(const ConfigNode& node);

struct Particle {
  double x_cell, y_cell, yaw_rad;  // continuous desdf-cell coordinates
  double weight;
};

class MonteCarloLocalizer {
 public:
  // free_cells: [rows, cols] mask of cells whose map pixel is free (where particles may start).
  MonteCarloLocalizer(int rows, int cols, int orientations, double cell_size_m,
                      std::vector<uint8_t> free_cells, MclOptions options);
  void InitUniform();
  // Multiplies weights by the likelihood volume ([rows, cols, O]), normalizes, resamples when
  // the effective sample size is low.
  void Update(const LikelihoodVolume& likelihood);
  // Moves every particle by the robot-frame motion plus noise.
  void Predict(const geometry::Pose2& motion);
  CellPose Estimate() const;
  const std::vector<Particle>& particles() const { return particles_; }
  // How often Update found no weight left (all particles off the map or zero likelihood) and
  // re-spread the particles uniformly (kidnapped-robot recovery). Callers report it.
  int reinitializations() const { return reinitializations_; }

 private:
  double Lookup(const LikelihoodVolume& l, const Particle& p) const;
  void Resample();
  int rows_, cols_, orientations_;
  double cell_size_m_;
  std::vector<uint8_t> free_cells_;
  std::vector<int> free_index_;
  MclOptions options_;
  std::mt19937_64 rng_;
  std::vector<Particle> particles_, scratch_;
  int reinitializations_ = 0;
};

}  // namespace floc::filters
