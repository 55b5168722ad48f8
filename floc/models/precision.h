#pragma once
// Mixed precision for training (train.precision: bf16): LibTorch's CPU autocast runs the ops it
// lists as safe in lower precision (convolutions, matrix products, linear layers) in bfloat16 on
// bfloat16 copies of their weights; the ops between them (batch norm, ReLU, additions) then see
// bfloat16 tensors, batch norm keeping its statistics and affine weights in float32. The weights,
// their gradients and the optimizer state stay float32. bfloat16 has float32's exponent range,
// so no loss scaling is needed. A thin wrapper of ATen's autocast state: LibTorch 1.13's C++ API
// has no scoped guard of its own.
#include <string>

namespace floc::models {

enum class Precision { kFp32, kBf16 };
const char* PrecisionName(Precision p);  // "fp32" | "bf16"

// While alive with Precision::kBf16, this thread's CPU ops autocast to bfloat16. On destruction
// the previous state comes back and autocast's cache of cast weights is dropped (the optimizer
// changes the weights before the next forward). With kFp32 it does nothing.
class ScopedAutocast {
 public:
  explicit ScopedAutocast(Precision p);
  ~ScopedAutocast();
  ScopedAutocast(const ScopedAutocast&) = delete;
  ScopedAutocast& operator=(const ScopedAutocast&) = delete;

 private:
  bool active_ = false, prev_enabled_ = false;
  int prev_dtype_ = 0;  // at::ScalarType, kept as int to keep ATen out of this header
};

// The precision of the ResNet trunks on this thread while alive (the trainer sets
// train.precision): at bf16 each trunk runs under ScopedAutocast and hands back float32 features,
// so the heads (cost volume, attention, depth distribution) stay float32. The trunks hold nearly
// all of a step's arithmetic. Autocasting the whole multi-view forward instead was slower (33.4
// against 35.8 samples/s for the CPU preset's F3Loc_m step: the heads' element-wise ops on
// bfloat16 and mixed tensors, e.g. aten::add 16.5 ms against 3.2 at float32), and it moved a
// step's gradient a little more (40 % against 35 % relative norm at random initialization;
// float32 itself moves 20 % when the images are rounded to bfloat16's precision, see
// tests/models_parity_test.cpp).
class ScopedTrunkPrecision {
 public:
  explicit ScopedTrunkPrecision(Precision p);
  ~ScopedTrunkPrecision();
  ScopedTrunkPrecision(const ScopedTrunkPrecision&) = delete;
  ScopedTrunkPrecision& operator=(const ScopedTrunkPrecision&) = delete;

 private:
  Precision previous_;
};
Precision TrunkPrecision();  // this thread's, kFp32 unless a ScopedTrunkPrecision says otherwise

// Whether this CPU has bfloat16 arithmetic (the avx512_bf16 or amx_bf16 flag in /proc/cpuinfo).
// Without it oneDNN emulates bfloat16 and a bf16 step is slower than float32.
bool CpuHasBf16();

}  // namespace floc::models
