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

// Whether this CPU has bfloat16 arithmetic (the avx512_bf16 or amx_bf16 flag in /proc/cpuinfo).
// Without it oneDNN emulates bfloat16 and a bf16 step is slower than float32.
bool CpuHasBf16();

}  // namespace floc::models
