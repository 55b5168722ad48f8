#include "filters/likelihood.h"

#include <fmt/format.h>

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "floc/core/config.h"
#include "floc/core/error.h"

namespace floc::filters {
namespace {

void Resize(LikelihoodVolume* out, int rows, int cols, int O) {
  out->rows = rows;
  out->cols = cols;
  out->orientations = O;
  out->prob.resize(static_cast<size_t>(rows) * cols * O);
  out->prob_2d.resize(static_cast<size_t>(rows) * cols);
  out->argmax_o.resize(static_cast<size_t>(rows) * cols);
}

void CheckInputs(int rows, int cols, int O, const float* rays, int V) {
  if (rows <= 0 || cols <= 0 || O <= 0) throw Error(fmt::format("likelihood: empty desdf {}x{}x{}", rows, cols, O));
  if (V <= 0 || V > O) throw Error(fmt::format("likelihood: need 1..{} rays (got {})", O, V));
  for (int v = 0; v < V; ++v) {
    if (!std::isfinite(rays[v])) throw Error(fmt::format("likelihood: ray {} is not finite ({})", v, rays[v]));
  }
}

void MaxOverOrientation(const float* p, int O, float* best, int32_t* best_o) {
  float m = p[0];
  int32_t mo = 0;
  for (int o = 1; o < O; ++o) {
    if (p[o] > m) {
      m = p[o];
      mo = o;
    }
  }
  *best = m;
  *best_o = mo;
}

}  // namespace

LikelihoodOptions LoadLikelihoodOptions(const ConfigNode& node) {
  LikelihoodOptions o;
  o.lambda = node.GetDouble("lambda", o.lambda, 1e-6, 1e9);
  o.threads = node.GetInt("threads", o.threads, 0, 4096);
  node.Finish();
  return o;
}

void ComputeLikelihood(const float* desdf, int rows, int cols, int O, const float* rays, int V,
                       const LikelihoodOptions& options, LikelihoodVolume* out) {
  CheckInputs(rows, cols, O, rays, V);
  Resize(out, rows, cols, O);
  const int front = V / 2;
  std::vector<float> rev(V);
  for (int v = 0; v < V; ++v) rev[v] = rays[V - 1 - v];
  const float neg_inv_lambda = static_cast<float>(-1.0 / options.lambda);
#pragma omp parallel num_threads(ResolveThreads(options.threads))
  {
    std::vector<float> pad(O + V);
#pragma omp for schedule(static)
    for (int r = 0; r < rows; ++r) {
      float* row_prob = out->prob.data() + static_cast<size_t>(r) * cols * O;
      for (int c = 0; c < cols; ++c) {
        const float* cell = desdf + (static_cast<size_t>(r) * cols + c) * O;
        // pad[j] = cell[(j - front) mod O]: the circular window start for o is pad[o].
        for (int j = 0; j < O + V; ++j) pad[j] = cell[((j - front) % O + O) % O];
        float* cost = row_prob + static_cast<size_t>(c) * O;
        for (int o = 0; o < O; ++o) cost[o] = 0.f;
        for (int v = 0; v < V; ++v) {
          const float rv = rev[v];
          const float* p = pad.data() + v;
          for (int o = 0; o < O; ++o) cost[o] += std::fabs(p[o] - rv);
        }
      }
      // Vectorized exp over the whole row (Eigen's packet math).
      Eigen::Map<Eigen::ArrayXf> row(row_prob, static_cast<Eigen::Index>(cols) * O);
      row = (row * neg_inv_lambda).exp();
      for (int c = 0; c < cols; ++c) {
        const size_t i = static_cast<size_t>(r) * cols + c;
        MaxOverOrientation(row_prob + static_cast<size_t>(c) * O, O, &out->prob_2d[i], &out->argmax_o[i]);
      }
    }
  }
}

void ComputeLikelihoodPlain(const float* desdf, int rows, int cols, int O, const float* rays,
                            int V, double lambda, LikelihoodVolume* out) {
  CheckInputs(rows, cols, O, rays, V);
  Resize(out, rows, cols, O);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const size_t cell = static_cast<size_t>(r) * cols + c;
      for (int o = 0; o < O; ++o) {
        double cost = 0;
        for (int v = 0; v < V; ++v) {
          const int oo = ((o + v - V / 2) % O + O) % O;
          cost += std::fabs(static_cast<double>(desdf[cell * O + oo]) - rays[V - 1 - v]);
        }
        out->prob[cell * O + o] = static_cast<float>(std::exp(-cost / lambda));
      }
      MaxOverOrientation(&out->prob[cell * O], O, &out->prob_2d[cell], &out->argmax_o[cell]);
    }
  }
}

CellPose ArgmaxPose(const float* prob_2d, const int32_t* argmax_o, int rows, int cols, int O) {
  size_t best = 0;
  const size_t n = static_cast<size_t>(rows) * cols;
  for (size_t i = 1; i < n; ++i) {
    if (prob_2d[i] > prob_2d[best]) best = i;
  }
  CellPose p;
  p.x_cell = static_cast<double>(best % cols);
  p.y_cell = static_cast<double>(best / cols);
  p.yaw_rad = argmax_o[best] / static_cast<double>(O) * 2 * M_PI;
  p.score = prob_2d[best];
  return p;
}

CellPose ArgmaxPoseOfVolume(const float* volume, int rows, int cols, int O) {
  std::vector<float> m(static_cast<size_t>(rows) * cols);
  std::vector<int32_t> a(m.size());
  for (size_t i = 0; i < m.size(); ++i) MaxOverOrientation(volume + i * O, O, &m[i], &a[i]);
  return ArgmaxPose(m.data(), a.data(), rows, cols, O);
}

}  // namespace floc::filters
