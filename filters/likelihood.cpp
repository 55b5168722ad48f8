#include "filters/likelihood.h"

#include <fmt/format.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "filters/packet_span.h"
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
  if (rows <= 0 || cols <= 0 || O <= 0)
    throw Error(fmt::format("likelihood: empty desdf {}x{}x{}", rows, cols, O));
  if (V <= 0 || V > O) throw Error(fmt::format("likelihood: need 1..{} rays (got {})", O, V));
  for (int v = 0; v < V; ++v) {
    if (!std::isfinite(rays[v]))
      throw Error(fmt::format("likelihood: ray {} is not finite ({})", v, rays[v]));
  }
}

void MaxOverOrientation(const float* p, int O, float* best, int32_t* best_o) {
  // First maximum on ties, as torch.max. (An Eigen maxCoeff + scan was measured slower.)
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

// x[i] = exp(x[i]) for i < n, every element through the packet exp. (Eigen's own vectorized
// assignment peels the unaligned head and the tail of a map with the scalar exp, whose last bit
// can differ from the packet exp's: the result would depend on the buffer's address.) The head
// before the first packet-aligned element and the tail run as one padded packet each, so that
// the loop between them loads and stores aligned packets.
void ExpPart(float* x, size_t n) {  // n < one packet's lanes
  constexpr size_t kLanes = simd::ei::unpacket_traits<simd::Packet>::size;
  alignas(64) float part[kLanes] = {};
  std::memcpy(part, x, sizeof(float) * n);
  simd::ei::pstore(part, simd::ei::pexp(simd::ei::pload<simd::Packet>(part)));
  std::memcpy(x, part, sizeof(float) * n);
}
void ExpInPlace(float* x, size_t n) {
  constexpr size_t kLanes = simd::ei::unpacket_traits<simd::Packet>::size;
  constexpr size_t kBytes = kLanes * sizeof(float);
  const size_t misaligned = reinterpret_cast<uintptr_t>(x) % kBytes;
  // (A buffer that is not even float-aligned runs unaligned below.)
  const size_t head = misaligned == 0 || misaligned % sizeof(float) != 0
                          ? 0
                          : std::min(n, (kBytes - misaligned) / sizeof(float));
  if (head > 0) ExpPart(x, head);
  size_t i = head;
  if (reinterpret_cast<uintptr_t>(x + i) % kBytes == 0) {
    // Two packets an iteration: their exps interleave (one exp is a long dependency chain).
    for (; i + 2 * kLanes <= n; i += 2 * kLanes) {
      const simd::Packet a = simd::ei::pload<simd::Packet>(x + i);
      const simd::Packet b = simd::ei::pload<simd::Packet>(x + i + kLanes);
      simd::ei::pstore(x + i, simd::ei::pexp(a));
      simd::ei::pstore(x + i + kLanes, simd::ei::pexp(b));
    }
    for (; i + kLanes <= n; i += kLanes)
      simd::ei::pstore(x + i, simd::ei::pexp(simd::ei::pload<simd::Packet>(x + i)));
  } else {
    for (; i + kLanes <= n; i += kLanes)
      simd::ei::pstoreu(x + i, simd::ei::pexp(simd::ei::ploadu<simd::Packet>(x + i)));
  }
  if (i < n) ExpPart(x + i, n - i);
}

// The same for a compile-time orientation count, with packet reductions.
template <int kO>
void MaxOverOrientation(const float* p, float* best, int32_t* best_o) {
  const float m = simd::Span<kO>::Max(p);
  const float first = simd::Span<kO>::FirstIndexOf(p, m);
  *best = m;
  *best_o = first < kO ? static_cast<int32_t>(first) : 0;  // a NaN maximum matches nothing
}

// One row of cells, generic orientation count: Eigen maps over the cost vector.
void LikelihoodRowGeneric(const float* desdf_row, int cols, int O, const float* rev, int V,
                          float neg_inv_lambda, float* pad, float* row_prob, float* row_2d,
                          int32_t* row_arg) {
  const int front = V / 2;
  for (int c = 0; c < cols; ++c) {
    const float* cell = desdf_row + static_cast<size_t>(c) * O;
    // pad[j] = cell[(j - front) mod O], built without a modulo per element.
    for (int j = 0; j < front; ++j) pad[j] = cell[O - front + j];
    for (int j = 0; j < O; ++j) pad[front + j] = cell[j];
    for (int j = 0; j < V - front; ++j) pad[front + O + j] = cell[j % O];
    float* acc = row_prob + static_cast<size_t>(c) * O;
    Eigen::Map<Eigen::ArrayXf> cost(acc, O);
    cost.setZero();
    for (int v = 0; v < V; ++v)
      cost += (Eigen::Map<const Eigen::ArrayXf>(pad + v, O) - rev[v]).abs();
    cost *= neg_inv_lambda;
  }
  ExpInPlace(row_prob, static_cast<size_t>(cols) * O);
  for (int c = 0; c < cols; ++c)
    MaxOverOrientation(row_prob + static_cast<size_t>(c) * O, O, &row_2d[c], &row_arg[c]);
}

// One row of cells for a compile-time orientation count (36, the common case). The circular
// pads of the whole row are built first, so that the cost loop's unaligned packet loads never
// wait on the stores that built them (a load spanning several recent stores cannot be
// forwarded and stalls); the cost vector stays in registers (simd::Regs); the exp runs over
// the whole row; max and first argmax are packet reductions.
template <int kO>
void LikelihoodRow(const float* desdf_row, int cols, const float* rev, int V, float neg_inv_lambda,
                   float* pad, float* row_prob, float* row_2d, int32_t* row_arg) {
  const int front = V / 2, width = kO + V;
  for (int c = 0; c < cols; ++c) {
    const float* cell = desdf_row + static_cast<size_t>(c) * kO;
    float* p = pad + static_cast<size_t>(c) * width;
    std::memcpy(p, cell + kO - front, sizeof(float) * front);
    std::memcpy(p + front, cell, sizeof(float) * kO);
    for (int j = 0; j < V - front; ++j) p[front + kO + j] = cell[j % kO];
  }
  for (int c = 0; c < cols; ++c) {
    const float* p = pad + static_cast<size_t>(c) * width;
    simd::Regs<simd::Packet, kO> cost;
    cost.Zero();
    for (int v = 0; v < V; ++v) cost.AbsDiffAdd(p + v, rev[v]);
    float* dst = row_prob + static_cast<size_t>(c) * kO;
    cost.Store(dst);
    simd::Span<kO>::Scale(dst, dst, neg_inv_lambda);
  }
  ExpInPlace(row_prob, static_cast<size_t>(cols) * kO);
  for (int c = 0; c < cols; ++c) {
    MaxOverOrientation<kO>(row_prob + static_cast<size_t>(c) * kO, &row_2d[c], &row_arg[c]);
  }
}

}  // namespace

LikelihoodOptions LoadLikelihoodOptions(const ConfigNode& node) {
  LikelihoodOptions o;
  o.lambda = node.GetDouble("lambda", o.lambda, 1e-6, 1e9);
  node.Refuse("threads", "threads are set by the top-level `threads` key");
  node.Finish();
  return o;
}

void ComputeLikelihood(const float* desdf, int rows, int cols, int O, const float* rays, int V,
                       const LikelihoodOptions& options, LikelihoodVolume* out) {
  CheckInputs(rows, cols, O, rays, V);
  Resize(out, rows, cols, O);
  std::vector<float> rev(V);
  for (int v = 0; v < V; ++v) rev[v] = rays[V - 1 - v];
  const float neg_inv_lambda = static_cast<float>(-1.0 / options.lambda);
#pragma omp parallel num_threads(ResolveThreads(options.threads))
  {
    std::vector<float> pad(static_cast<size_t>(O == 36 ? cols : 1) * (O + V));
#pragma omp for schedule(static)
    for (int r = 0; r < rows; ++r) {
      const size_t cell0 = static_cast<size_t>(r) * cols;
      const float* drow = desdf + cell0 * O;
      float* prow = out->prob.data() + cell0 * O;
      if (O == 36) {
        LikelihoodRow<36>(drow, cols, rev.data(), V, neg_inv_lambda, pad.data(), prow,
                          &out->prob_2d[cell0], &out->argmax_o[cell0]);
      } else {
        LikelihoodRowGeneric(drow, cols, O, rev.data(), V, neg_inv_lambda, pad.data(), prow,
                             &out->prob_2d[cell0], &out->argmax_o[cell0]);
      }
    }
  }
}

void ComputeLikelihoodPlain(const float* desdf, int rows, int cols, int O, const float* rays, int V,
                            double lambda, LikelihoodVolume* out) {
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
  if (O == 36) {
    for (size_t i = 0; i < m.size(); ++i) {
      MaxOverOrientation<36>(volume + i * O, &m[i], &a[i]);
    }
  } else {
    for (size_t i = 0; i < m.size(); ++i) MaxOverOrientation(volume + i * O, O, &m[i], &a[i]);
  }
  return ArgmaxPose(m.data(), a.data(), rows, cols, O);
}

}  // namespace floc::filters
