#pragma once
// Flush-to-zero / denormals-are-zero for the current thread while in scope. Beliefs that decay
// far from the mode reach the denormal range over long runs, where every multiply costs ~100x.
#if defined(__SSE__) || defined(__x86_64__)
#include <pmmintrin.h>
#include <xmmintrin.h>
#endif

namespace floc::filters {

class FlushDenormalsScope {
 public:
#if defined(__SSE__) || defined(__x86_64__)
  FlushDenormalsScope() : saved_(_mm_getcsr()) { _mm_setcsr(saved_ | 0x8040); }
  ~FlushDenormalsScope() { _mm_setcsr(saved_); }

 private:
  unsigned int saved_;
#else
  FlushDenormalsScope() {}
#endif
};

}  // namespace floc::filters
