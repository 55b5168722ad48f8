#pragma once
// Threads: how many, and a parallel loop whose body may throw.
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>

namespace floc {

// Resolves a thread count: 0 (or less) means all hardware threads.
int ResolveThreads(int requested);

// for (i = 0; i < n; ++i) fn(i) on ResolveThreads(threads) OpenMP threads, `chunk` iterations
// at a time (dynamic schedule). An exception must not leave an OpenMP region (that is
// std::terminate), so the first one thrown is kept, the remaining iterations are skipped, and it
// is rethrown here after the loop with its type (a floc::Error stays a floc::Error).
template <typename Fn>
void ParallelFor(int64_t n, int threads, Fn&& fn, int64_t chunk = 1) {
  std::exception_ptr first;
  std::mutex mutex;
  std::atomic<bool> failed{false};
  const int nthreads = ResolveThreads(threads);
#pragma omp parallel for schedule(dynamic, chunk) num_threads(nthreads)
  for (int64_t i = 0; i < n; ++i) {
    if (failed.load(std::memory_order_relaxed)) continue;
    try {
      fn(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!first) first = std::current_exception();
      failed = true;
    }
  }
  if (first) std::rethrow_exception(first);
}

}  // namespace floc
