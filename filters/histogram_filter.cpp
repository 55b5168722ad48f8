#include "filters/histogram_filter.h"

#include <fmt/format.h>
#include <omp.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "filters/numeric.h"
#include "filters/packet_span.h"
#include "floc/core/config.h"
#include "floc/core/error.h"

namespace floc::filters {
namespace {

struct Kernels {
  int th = 0, rh = 0;         // half sizes
  std::vector<float> kx, ky;  // [t][O]: normalized 1-D factors per orientation
  std::vector<double> k2d;    // [O][t][t]: the reference's normalized 2-D kernels
  std::vector<float> kr;      // [r]: rotation kernel over offsets -rh..rh
};

void CheckOptions(const MotionModelOptions& o) {
  if (o.trans_kernel_size < 1 || o.trans_kernel_size % 2 == 0) {
    throw Error(fmt::format("motion model: trans_kernel_size must be odd and >= 1 (got {})",
                            o.trans_kernel_size));
  }
  if (o.rot_kernel_size < 1 || o.rot_kernel_size % 2 == 0) {
    throw Error(fmt::format("motion model: rot_kernel_size must be odd and >= 1 (got {})",
                            o.rot_kernel_size));
  }
  if (!(o.sigma_x_m > 0 && o.sigma_y_m > 0 && o.sigma_yaw_rad > 0 && o.cell_size_m > 0)) {
    throw Error("motion model: sigmas and cell_size_m must be > 0");
  }
}

// exp(-(gx - cx)^2 / sx^2 - (gy - cy)^2 / sy^2) (no factor 1/2, as the reference) factors into
// an x part and a y part; normalizing each factor normalizes the product.
Kernels BuildKernels(int O, const geometry::Pose2& m, const MotionModelOptions& opt, bool full) {
  CheckOptions(opt);
  Kernels k;
  const int t = opt.trans_kernel_size, r = opt.rot_kernel_size;
  k.th = (t - 1) / 2;
  k.rh = (r - 1) / 2;
  k.kx.resize(static_cast<size_t>(t) * O);
  k.ky.resize(static_cast<size_t>(t) * O);
  if (full) k.k2d.resize(static_cast<size_t>(O) * t * t);
  for (int o = 0; o < O; ++o) {
    const double th = o / static_cast<double>(O) * 2 * M_PI;
    const double cx = m.x_m * std::cos(th) - m.y_m * std::sin(th);
    const double cy = m.x_m * std::sin(th) + m.y_m * std::cos(th);
    std::vector<double> ex(t), ey(t);
    double sx = 0, sy = 0;
    for (int j = 0; j < t; ++j) {
      const double g = (j - k.th) * opt.cell_size_m;
      ex[j] = std::exp(-(g - cx) * (g - cx) / (opt.sigma_x_m * opt.sigma_x_m));
      ey[j] = std::exp(-(g - cy) * (g - cy) / (opt.sigma_y_m * opt.sigma_y_m));
      sx += ex[j];
      sy += ey[j];
    }
    if (!(sx > 0 && sy > 0)) {
      throw Error(
          fmt::format("motion model: the motion ({}, {}) m lies outside the {}-cell kernel "
                      "(every weight underflows); enlarge trans_kernel_size",
                      m.x_m, m.y_m, t));
    }
    for (int j = 0; j < t; ++j) {
      k.kx[static_cast<size_t>(j) * O + o] = static_cast<float>(ex[j] / sx);
      k.ky[static_cast<size_t>(j) * O + o] = static_cast<float>(ey[j] / sy);
    }
    if (full) {
      double s = 0;
      for (int i = 0; i < t; ++i)
        for (int j = 0; j < t; ++j) s += ex[j] * ey[i];
      for (int i = 0; i < t; ++i)
        for (int j = 0; j < t; ++j)
          k.k2d[(static_cast<size_t>(o) * t + i) * t + j] = ex[j] * ey[i] / s;
    }
  }
  k.kr.resize(r);
  for (int i = 0; i < r; ++i) {
    const double g = (i - k.rh) / static_cast<double>(O) * 2 * M_PI;
    k.kr[i] = static_cast<float>(
        std::exp(-(g - m.yaw_rad) * (g - m.yaw_rad) / (opt.sigma_yaw_rad * opt.sigma_yaw_rad)));
  }
  return k;
}

void CheckMotion(const geometry::Pose2& m) {
  if (!std::isfinite(m.x_m) || !std::isfinite(m.y_m) || !std::isfinite(m.yaw_rad)) {
    throw Error(
        fmt::format("motion update: motion ({}, {}, {}) is not finite", m.x_m, m.y_m, m.yaw_rad));
  }
}

void Normalize(float* v, size_t n, const char* what) {
  double s = 0;
#pragma omp simd reduction(+ : s)
  for (size_t i = 0; i < n; ++i) s += v[i];
  if (!(s > 0) || !std::isfinite(s)) {
    throw Error(fmt::format("{}: the volume has no finite positive mass (sum {})", what, s));
  }
  const float inv = static_cast<float>(1.0 / s);
  for (size_t i = 0; i < n; ++i) v[i] *= inv;
}

}  // namespace

MotionModelOptions TrackingMotionOptions() {
  MotionModelOptions o;
  o.sigma_yaw_rad = 0.1;
  o.sigma_x_m = 0.1;
  o.sigma_y_m = 0.1;
  o.trans_kernel_size = 7;
  o.rot_kernel_size = 7;
  return o;
}

MotionModelOptions LoadMotionModelOptions(const ConfigNode& node, MotionModelOptions o) {
  o.sigma_yaw_rad = node.GetDouble("sigma_yaw_rad", o.sigma_yaw_rad, 1e-6, 10.0);
  o.sigma_x_m = node.GetDouble("sigma_x_m", o.sigma_x_m, 1e-6, 100.0);
  o.sigma_y_m = node.GetDouble("sigma_y_m", o.sigma_y_m, 1e-6, 100.0);
  o.trans_kernel_size = node.GetInt("trans_kernel_size", o.trans_kernel_size, 1, 101);
  o.rot_kernel_size = node.GetInt("rot_kernel_size", o.rot_kernel_size, 1, 101);
  node.Refuse("cell_size_m", "the grid is the DESDF's (set desdf.cell_size_m)");
  node.Refuse("threads", "threads are set by the top-level `threads` key");
  CheckOptions(o);
  node.Finish();
  return o;
}

namespace {

// Output rows [y0, y1) of the motion update, unnormalized; returns their mass. The row pass
// (along columns) fills a ring of t rows, so each input row is read once per band and the
// column pass and the rotation kernel run on data in cache.
// acc += w * x over O contiguous floats, through Eigen maps (the generic orientation count).
inline void FmaGeneric(float* acc, const float* w, const float* x, int O) {
  Eigen::Map<Eigen::ArrayXf>(acc, O) +=
      Eigen::Map<const Eigen::ArrayXf>(w, O) * Eigen::Map<const Eigen::ArrayXf>(x, O);
}
inline void FmaGeneric(float* acc, float w, const float* x, int O) {
  Eigen::Map<Eigen::ArrayXf>(acc, O) += w * Eigen::Map<const Eigen::ArrayXf>(x, O);
}

double MotionBandGeneric(const float* in, int rows, int cols, int O, const Kernels& k, int t, int r,
                         int y0, int y1, float* out) {
  const int th = k.th, rh = k.rh;
  const size_t plane = static_cast<size_t>(cols) * O;
  std::vector<float> ring(static_cast<size_t>(t) * plane);
  std::vector<float> col(O + 2 * rh);
  std::vector<float> acc(O);
  auto row_pass = [&](int ys) {
    // tmp(ys, x) = sum_dx kx(dx) in(ys, x - dx): a true convolution (mass moves by +dx).
    const float* src = in + ys * plane;
    float* dst = ring.data() + static_cast<size_t>(ys % t) * plane;
    for (int x = 0; x < cols; ++x) {
      float* d = dst + static_cast<size_t>(x) * O;
      std::fill(d, d + O, 0.f);
      const int j0 = std::max(0, x + th - (cols - 1)), j1 = std::min(t - 1, x + th);
      for (int j = j0; j <= j1; ++j) {
        FmaGeneric(d, k.kx.data() + static_cast<size_t>(j) * O,
                   src + static_cast<size_t>(x - (j - th)) * O, O);
      }
    }
  };
  double mass = 0;
  int next = std::max(0, y0 - th);
  for (int y = y0; y < y1; ++y) {
    for (; next <= std::min(rows - 1, y + th); ++next) row_pass(next);
    const int i0 = std::max(0, y + th - (rows - 1)), i1 = std::min(t - 1, y + th);
    float* dst = out + y * plane;
    for (int x = 0; x < cols; ++x) {
      float* c = col.data() + rh;
      std::fill(c, c + O, 0.f);
      for (int i = i0; i <= i1; ++i) {
        const int ys = y - (i - th);
        FmaGeneric(c, k.ky.data() + static_cast<size_t>(i) * O,
                   ring.data() + static_cast<size_t>(ys % t) * plane + static_cast<size_t>(x) * O,
                   O);
      }
      for (int i = 0; i < rh; ++i) {
        col[i] = c[O - rh + i];
        col[rh + O + i] = c[i];
      }
      // out(o) = sum_k kr(k) in(o - k), k = -rh..rh: mass at o moves to o + k.
      float* d = dst + static_cast<size_t>(x) * O;
      std::fill(d, d + O, 0.f);
      for (int i = 0; i < r; ++i) FmaGeneric(d, k.kr[i], c - (i - rh), O);
      for (int o = 0; o < O; ++o) mass += d[o];
    }
  }
  return mass;
}

// The same for a compile-time orientation count (36, the common case): accumulators in
// registers (simd::Regs, no scalar tail), and the rotation pass runs over a whole row after
// the column pass has written it with its circular pads, so that its unaligned loads never
// wait on the stores that wrote them.
template <int kO>
double MotionBand(const float* in, int rows, int cols, const Kernels& k, int t, int r, int y0,
                  int y1, float* out) {
  using Acc = simd::Regs<simd::Packet, kO>;
  const int th = k.th, rh = k.rh;
  const size_t plane = static_cast<size_t>(cols) * kO;
  const int width = kO + 2 * rh;  // one padded column of the rotation pass
  std::vector<float> ring(static_cast<size_t>(t) * plane);
  std::vector<float> padded(static_cast<size_t>(cols) * width);
  alignas(64) float row_mass[kO];
  auto row_pass = [&](int ys) {
    // tmp(ys, x) = sum_dx kx(dx) in(ys, x - dx): a true convolution (mass moves by +dx).
    const float* src = in + ys * plane;
    float* dst = ring.data() + static_cast<size_t>(ys % t) * plane;
    for (int x = 0; x < cols; ++x) {
      Acc acc;
      acc.Zero();
      const int j0 = std::max(0, x + th - (cols - 1)), j1 = std::min(t - 1, x + th);
      for (int j = j0; j <= j1; ++j) {
        acc.Fma(k.kx.data() + static_cast<size_t>(j) * kO,
                src + static_cast<size_t>(x - (j - th)) * kO);
      }
      acc.Store(dst + static_cast<size_t>(x) * kO);
    }
  };
  double mass = 0;
  int next = std::max(0, y0 - th);
  for (int y = y0; y < y1; ++y) {
    for (; next <= std::min(rows - 1, y + th); ++next) row_pass(next);
    const int i0 = std::max(0, y + th - (rows - 1)), i1 = std::min(t - 1, y + th);
    for (int x = 0; x < cols; ++x) {
      Acc acc;
      acc.Zero();
      for (int i = i0; i <= i1; ++i) {
        const int ys = y - (i - th);
        acc.Fma(k.ky.data() + static_cast<size_t>(i) * kO,
                ring.data() + static_cast<size_t>(ys % t) * plane + static_cast<size_t>(x) * kO);
      }
      float* c = padded.data() + static_cast<size_t>(x) * width + rh;
      acc.Store(c);
      for (int i = 0; i < rh; ++i) {
        c[i - rh] = c[kO - rh + i];
        c[kO + i] = c[i];
      }
    }
    // out(o) = sum_k kr(k) in(o - k), k = -rh..rh: mass at o moves to o + k. Per-orientation
    // mass accumulators keep the reduction vectorized.
    float* dst = out + y * plane;
    std::fill(row_mass, row_mass + kO, 0.f);
    for (int x = 0; x < cols; ++x) {
      const float* c = padded.data() + static_cast<size_t>(x) * width + rh;
      Acc acc;
      acc.Zero();
      for (int i = 0; i < r; ++i) acc.Fma(k.kr[i], c - (i - rh));
      float* d = dst + static_cast<size_t>(x) * kO;
      acc.Store(d);
      simd::Span<kO>::Add(row_mass, d);
    }
    for (int o = 0; o < kO; ++o) mass += row_mass[o];
  }
  return mass;
}

}  // namespace

void MotionUpdate(const float* in, int rows, int cols, int O, const geometry::Pose2& motion,
                  const MotionModelOptions& options, float* out) {
  CheckMotion(motion);
  const Kernels k = BuildKernels(O, motion, options, false);
  if (k.rh > O)
    throw Error(fmt::format("motion model: rot_kernel_size {} exceeds 2 O + 1 for O = {}",
                            options.rot_kernel_size, O));
  const int t = options.trans_kernel_size, r = options.rot_kernel_size;
  const int threads = std::max(1, std::min(ResolveThreads(options.threads), rows));
  const size_t n = static_cast<size_t>(rows) * cols * O;
  double mass = 0;
#pragma omp parallel num_threads(threads) reduction(+ : mass)
  {
    FlushDenormalsScope ftz;
    const int id = omp_get_thread_num(), nt = omp_get_num_threads();
    const int y0 = static_cast<int>(static_cast<int64_t>(rows) * id / nt);
    const int y1 = static_cast<int>(static_cast<int64_t>(rows) * (id + 1) / nt);
    if (y1 > y0) {
      mass += O == 36 ? MotionBand<36>(in, rows, cols, k, t, r, y0, y1, out)
                      : MotionBandGeneric(in, rows, cols, O, k, t, r, y0, y1, out);
    }
  }
  if (!(mass > 0) || !std::isfinite(mass)) {
    throw Error(
        fmt::format("motion update: the volume has no finite positive mass (sum {})", mass));
  }
  const float inv = static_cast<float>(1.0 / mass);
#pragma omp parallel for simd num_threads(threads) schedule(static)
  for (size_t i = 0; i < n; ++i) out[i] *= inv;
}

void MotionUpdatePlain(const float* in, int rows, int cols, int O, const geometry::Pose2& motion,
                       const MotionModelOptions& options, float* out) {
  CheckMotion(motion);
  const Kernels k = BuildKernels(O, motion, options, true);
  const int t = options.trans_kernel_size, th = k.th, rh = k.rh;
  const size_t n = static_cast<size_t>(rows) * cols * O;
  std::vector<double> trans(n, 0.0);
  for (int o = 0; o < O; ++o) {
    for (int y = 0; y < rows; ++y) {
      for (int x = 0; x < cols; ++x) {
        double acc = 0;
        for (int i = 0; i < t; ++i) {
          for (int j = 0; j < t; ++j) {
            const int ys = y - (i - th), xs = x - (j - th);
            if (ys < 0 || ys >= rows || xs < 0 || xs >= cols) continue;
            acc += k.k2d[(static_cast<size_t>(o) * t + i) * t + j] *
                   in[(static_cast<size_t>(ys) * cols + xs) * O + o];
          }
        }
        trans[(static_cast<size_t>(y) * cols + x) * O + o] = acc;
      }
    }
  }
  double total = 0;
  std::vector<double> rot(n, 0.0);
  for (size_t cell = 0; cell < n / O; ++cell) {
    for (int o = 0; o < O; ++o) {
      double acc = 0;
      for (int i = 0; i < options.rot_kernel_size; ++i) {
        const int src = ((o - (i - rh)) % O + O) % O;
        acc += k.kr[i] * trans[cell * O + src];
      }
      rot[cell * O + o] = acc;
      total += acc;
    }
  }
  for (size_t i = 0; i < n; ++i) out[i] = static_cast<float>(rot[i] / total);
}

HistogramFilter::HistogramFilter(int rows, int cols, int orientations, MotionModelOptions options)
    : rows_(rows), cols_(cols), orientations_(orientations), options_(options) {
  if (rows <= 0 || cols <= 0 || orientations <= 0) {
    throw Error(fmt::format("histogram filter: empty volume {}x{}x{}", rows, cols, orientations));
  }
  CheckOptions(options_);
  belief_.resize(static_cast<size_t>(rows) * cols * orientations);
  scratch_.resize(belief_.size());
  ResetUniform();
}

void HistogramFilter::ResetUniform() {
  std::fill(belief_.begin(), belief_.end(), 1.0f / static_cast<float>(belief_.size()));
}

void HistogramFilter::Update(const float* likelihood) {
  FlushDenormalsScope ftz;
  const size_t n = belief_.size();
  for (size_t i = 0; i < n; ++i) belief_[i] *= likelihood[i];
  Normalize(belief_.data(), n, "histogram filter update");
}

void HistogramFilter::Predict(const geometry::Pose2& motion) {
  MotionUpdate(belief_.data(), rows_, cols_, orientations_, motion, options_, scratch_.data());
  belief_.swap(scratch_);
}

CellPose HistogramFilter::Estimate() const {
  return ArgmaxPoseOfVolume(belief_.data(), rows_, cols_, orientations_);
}

}  // namespace floc::filters
