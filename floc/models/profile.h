#pragma once
// What a training step costs: floating-point operations counted by LibTorch's profiler, and the
// practical roofline of this machine (a large matrix product on the same threads).
#include <functional>
#include <string>
#include <vector>

namespace floc::models {

// Floating-point operations of the ATen calls made by `fn` on this thread, as LibTorch's
// profiler counts them (convolutions, matrix products, element-wise add and mul; a fused
// multiply-add is 2). Runs `fn` once.
double CountFlops(const std::function<void()>& fn);

// Where the time of `fn` goes: the ATen ops it calls, by self time (time not spent in the ops
// they call), largest first. Runs `fn` once under LibTorch's profiler (which slows it a little).
struct OpTime {
  std::string name;
  double self_ms = 0;
  int calls = 0;
};
std::vector<OpTime> ProfileOps(const std::function<void()>& fn);

// GFLOP/s of an n x n x n float matrix product on the current intra-op threads (median of
// `repeats`): one of the practical limits a training step is compared with.
double MatmulGflops(int n, int repeats);
// GFLOP/s of a 3 x 3 convolution, 128 -> 128 channels on a batch of 8 at 56 x 56 (a ResNet
// layer's shape, through LibTorch's oneDNN path), in NCHW and channels-last; the better of the
// two, median of `repeats`.
double ConvGflops(int repeats);

}  // namespace floc::models
