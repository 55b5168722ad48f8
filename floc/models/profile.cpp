#include "floc/models/profile.h"

#include <torch/csrc/autograd/profiler_legacy.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <vector>

namespace floc::models {

namespace {

namespace prof = torch::autograd::profiler;

// Runs fn once under LibTorch's legacy CPU profiler and returns its events, per thread.
prof::thread_event_lists Profile(const std::function<void()>& fn, bool with_flops) {
  prof::enableProfilerLegacy(torch::profiler::impl::ProfilerConfig(
      torch::profiler::impl::ProfilerState::CPU, /*report_input_shapes=*/with_flops,
      /*profile_memory=*/false, /*with_stack=*/false, with_flops));
  try {
    fn();
  } catch (...) {
    prof::disableProfilerLegacy();
    throw;
  }
  return prof::disableProfilerLegacy();
}

}  // namespace

double CountFlops(const std::function<void()>& fn) {
  // The profiler computes an op's flops from its input shapes.
  const prof::thread_event_lists lists = Profile(fn, /*with_flops=*/true);
  double flops = 0;
  for (const auto& list : lists) {
    for (auto e : list) {
      if (e.kindStr() == "push") flops += static_cast<double>(e.flops());
    }
  }
  return flops;
}

std::vector<OpTime> ProfileOps(const std::function<void()>& fn) {
  const prof::thread_event_lists lists = Profile(fn, /*with_flops=*/false);
  std::map<std::string, OpTime> by_name;
  for (const auto& list : lists) {
    // Ranges nest per thread: a pop closes the latest open push with its handle.
    struct Open {
      const prof::LegacyEvent* push;
      double children_us;
    };
    std::vector<Open> stack;
    for (const auto& e : list) {
      if (e.kindStr() == "push") {
        stack.push_back({&e, 0.0});
      } else if (e.kindStr() == "pop") {
        auto it = std::find_if(stack.rbegin(), stack.rend(),
                               [&](const Open& o) { return o.push->handle() == e.handle(); });
        if (it == stack.rend()) continue;
        const double total_us = it->push->cpuElapsedUs(e);
        OpTime& t = by_name[it->push->name()];
        t.name = it->push->name();
        t.self_ms += (total_us - it->children_us) / 1e3;
        ++t.calls;
        stack.erase(std::next(it).base(), stack.end());
        if (!stack.empty()) stack.back().children_us += total_us;
      }
    }
  }
  std::vector<OpTime> out;
  for (auto& [name, t] : by_name) out.push_back(t);
  std::sort(out.begin(), out.end(),
            [](const OpTime& a, const OpTime& b) { return a.self_ms > b.self_ms; });
  return out;
}

double MatmulGflops(int n, int repeats) {
  torch::NoGradGuard no_grad;
  const torch::Tensor a = torch::randn({n, n}), b = torch::randn({n, n});
  torch::Tensor c = torch::mm(a, b);  // warm-up
  std::vector<double> seconds;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    c = torch::mm(a, b);
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(seconds.begin(), seconds.end());
  return 2.0 * n * n * n / seconds[seconds.size() / 2] / 1e9;
}

double ConvGflops(int repeats) {
  torch::NoGradGuard no_grad;
  const int64_t n = 8, c = 128, hw = 56, k = 3;
  const double flops = 2.0 * n * c * hw * hw * c * k * k;
  double best = 0;
  for (const auto format : {c10::MemoryFormat::Contiguous, c10::MemoryFormat::ChannelsLast}) {
    const torch::Tensor x = torch::randn({n, c, hw, hw}).contiguous(format);
    const torch::Tensor w = torch::randn({c, c, k, k}).contiguous(format);
    torch::Tensor y = torch::conv2d(x, w, {}, 1, 1);  // warm-up
    std::vector<double> seconds;
    for (int i = 0; i < repeats; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      y = torch::conv2d(x, w, {}, 1, 1);
      seconds.push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(seconds.begin(), seconds.end());
    best = std::max(best, flops / seconds[seconds.size() / 2] / 1e9);
  }
  return best;
}

}  // namespace floc::models
