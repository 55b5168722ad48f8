#include "floc/cli/machine_limits.h"

#include <omp.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "floc/cli/common.h"
#include "floc/core/error.h"

namespace floc::cli {

double CopyGbps(int threads, int repeats) {
  const size_t n = size_t{64} << 20;  // 64 Mi floats: 256 MiB per buffer
  // Buffers aligned to 2 MiB: the copy's speed then does not depend on where the heap happened
  // to place them (page-offset buffers read 20 % lower), and each thread first-touches its part.
  const size_t bytes = n * sizeof(float), align = size_t{2} << 20;
  std::unique_ptr<float, decltype(&std::free)> a(
      static_cast<float*>(std::aligned_alloc(align, bytes)), &std::free);
  std::unique_ptr<float, decltype(&std::free)> b(
      static_cast<float*>(std::aligned_alloc(align, bytes)), &std::free);
  if (!a || !b) throw Error("machine limits: cannot allocate the copy's buffers");
  const size_t chunk = n / 64;
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int64_t k = 0; k < 64; ++k) {
    std::fill_n(a.get() + k * chunk, chunk, 1.0f);
    std::fill_n(b.get() + k * chunk, chunk, 0.0f);
  }
  const double ms = MedianMs(std::max(3, repeats / 3), [&] {
#pragma omp parallel for num_threads(threads) schedule(static)
    for (int64_t k = 0; k < 64; ++k)
      std::memcpy(b.get() + k * chunk, a.get() + k * chunk, chunk * sizeof(float));
  });
  if (b.get()[n / 2] != 1.0f) throw Error("machine limits: the copy did not copy");
  return 2.0 * static_cast<double>(n) * sizeof(float) / (ms * 1e6);
}

double FmaGflops(int threads, int repeats) {
  using V = Eigen::Array<float, 16, 1>;
  constexpr int kChains = 8;
  const int64_t iters = 20'000'000;
  std::vector<float> sink(static_cast<size_t>(threads), 0.0f);
  // At least 5 runs of ~25 ms: a single one is often taken before every thread is on a core.
  const double ms = MedianMs(std::max(5, repeats / 3), [&] {
#pragma omp parallel num_threads(threads)
    {
      V acc[kChains];
      for (int c = 0; c < kChains; ++c) acc[c] = V::Constant(1.0f + 1e-3f * c);
      const V m = V::Constant(0.999999f), add = V::Constant(1e-7f);
      for (int64_t i = 0; i < iters; ++i)
        for (int c = 0; c < kChains; ++c) acc[c] = acc[c] * m + add;
      float t = 0;
      for (int c = 0; c < kChains; ++c) t += acc[c].sum();
      sink[static_cast<size_t>(omp_get_thread_num())] = t;
    }
  });
  float total = 0;
  for (float x : sink) total += x;
  if (!std::isfinite(total)) throw Error("machine limits: the FMA loop diverged");
  return 2.0 * 16 * kChains * static_cast<double>(iters) * threads / (ms * 1e6);
}

}  // namespace floc::cli
