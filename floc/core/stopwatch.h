#pragma once
// Wall-clock intervals on the steady clock, as every trainer, evaluator and benchmark measures
// them. Torch-free.
#include <chrono>

namespace floc {

using Clock = std::chrono::steady_clock;

inline double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
inline double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
inline double MsSince(Clock::time_point t0) { return Ms(t0, Clock::now()); }

}  // namespace floc
