#pragma once
// Fixed-length float spans on Eigen's SIMD packets, for the filters' inner loops over the
// orientation axis. A fixed-size Eigen map of 36 floats runs its last 4 lanes as scalar code
// on a 16-lane machine (AVX-512) and makes the whole loop 2.5x slower; these helpers cover N
// floats with as many full packets as fit, then the next smaller packets (Eigen's `half`
// chain: 16 -> 8 -> 4 lanes), then scalars. Everything is unrolled at compile time, so a
// `Regs` accumulator stays in registers. Eigen has no such fixed-length span type; this is the
// small layer on top of its packet math (Eigen::internal: pset1, ploadu, pmadd, ...), which
// picks the instruction set the build targets (SSE, AVX, AVX-512, NEON).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <type_traits>

// GCC warns that a packet type's alignment attribute is dropped when it is a template argument
// (Regs<Packet16f, N>); nothing here relies on it (loads and stores are unaligned). GCC 12 also
// reports a false "maybe uninitialized" inside its own AVX-512 headers (_mm512_undefined_ps in
// the reductions). Both warnings are off for the files that use these helpers.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wignored-attributes"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace floc::filters::simd {

namespace ei = Eigen::internal;
using Packet = ei::packet_traits<float>::type;

template <class P, int N>
struct Regs;

// The scalar remainder, fewer floats than the smallest packet.
template <int N>
struct ScalarRegs {
  float s[N > 0 ? N : 1];
  void Zero() {
    for (int i = 0; i < N; ++i) s[i] = 0.f;
  }
  void Fma(const float* w, const float* x) {
    for (int i = 0; i < N; ++i) s[i] += w[i] * x[i];
  }
  void Fma(float w, const float* x) {
    for (int i = 0; i < N; ++i) s[i] += w * x[i];
  }
  void AbsDiffAdd(const float* x, float r) {
    for (int i = 0; i < N; ++i) s[i] += std::fabs(x[i] - r);
  }
  void Store(float* d) const {
    for (int i = 0; i < N; ++i) d[i] = s[i];
  }
};

template <class P, int N>
struct TailOf {
  static constexpr int kLanes = ei::unpacket_traits<P>::size;
  static constexpr int kRest = N % kLanes;
  using Half = typename ei::unpacket_traits<P>::half;
  // The next smaller packet when there is one (Eigen's smallest float packet is its own half).
  static constexpr bool kHasHalf = ei::unpacket_traits<Half>::size < kLanes;
  using type = std::conditional_t<kHasHalf, Regs<Half, kRest>, ScalarRegs<kRest>>;
};

// N floats held as packets of P plus a tail in smaller packets.
template <class P, int N>
struct Regs {
  static constexpr int kLanes = ei::unpacket_traits<P>::size;
  static constexpr int kFull = N / kLanes;
  static constexpr int kDone = kFull * kLanes;
  P v[kFull > 0 ? kFull : 1];
  typename TailOf<P, N>::type tail;

  void Zero() {
    for (int i = 0; i < kFull; ++i) v[i] = ei::pset1<P>(0.f);
    tail.Zero();
  }
  // this += w * x, element by element.
  void Fma(const float* w, const float* x) {
    for (int i = 0; i < kFull; ++i)
      v[i] = ei::pmadd(ei::ploadu<P>(w + i * kLanes), ei::ploadu<P>(x + i * kLanes), v[i]);
    tail.Fma(w + kDone, x + kDone);
  }
  // this += w * x with one weight.
  void Fma(float w, const float* x) {
    const P pw = ei::pset1<P>(w);
    for (int i = 0; i < kFull; ++i) v[i] = ei::pmadd(pw, ei::ploadu<P>(x + i * kLanes), v[i]);
    tail.Fma(w, x + kDone);
  }
  // this += |x - r|.
  void AbsDiffAdd(const float* x, float r) {
    const P pr = ei::pset1<P>(r);
    for (int i = 0; i < kFull; ++i)
      v[i] = ei::padd(v[i], ei::pabs(ei::psub(ei::ploadu<P>(x + i * kLanes), pr)));
    tail.AbsDiffAdd(x + kDone, r);
  }
  void Store(float* d) const {
    for (int i = 0; i < kFull; ++i) ei::pstoreu(d + i * kLanes, v[i]);
    tail.Store(d + kDone);
  }
};

// Operations on N floats in memory.
template <int N, class P = Packet>
struct Span {
  static constexpr int kLanes = ei::unpacket_traits<P>::size;
  static constexpr int kDone = N / kLanes * kLanes;
  using Tail = Span<N - kDone, typename ei::unpacket_traits<P>::half>;
  static constexpr bool kHasHalf = TailOf<P, N>::kHasHalf;

  // acc += x.
  static void Add(float* acc, const float* x) {
    for (int i = 0; i < kDone; i += kLanes)
      ei::pstoreu(acc + i, ei::padd(ei::ploadu<P>(acc + i), ei::ploadu<P>(x + i)));
    if constexpr (N > kDone) {
      if constexpr (kHasHalf) {
        Tail::Add(acc + kDone, x + kDone);
      } else {
        for (int i = kDone; i < N; ++i) acc[i] += x[i];
      }
    }
  }
  // dst = s * x.
  static void Scale(float* dst, const float* x, float s) {
    const P ps = ei::pset1<P>(s);
    for (int i = 0; i < kDone; i += kLanes)
      ei::pstoreu(dst + i, ei::pmul(ei::ploadu<P>(x + i), ps));
    if constexpr (N > kDone) {
      if constexpr (kHasHalf) {
        Tail::Scale(dst + kDone, x + kDone, s);
      } else {
        for (int i = kDone; i < N; ++i) dst[i] = x[i] * s;
      }
    }
  }
  // The largest element (N >= 1).
  static float Max(const float* x) {
    float m = -INFINITY;
    if constexpr (kDone > 0) {
      P pm = ei::ploadu<P>(x);
      for (int i = kLanes; i < kDone; i += kLanes) pm = ei::pmax(pm, ei::ploadu<P>(x + i));
      m = ei::predux_max(pm);
    }
    if constexpr (N > kDone) {
      if constexpr (kHasHalf) {
        m = std::max(m, Tail::Max(x + kDone));
      } else {
        for (int i = kDone; i < N; ++i) m = std::max(m, x[i]);
      }
    }
    return m;
  }
  // The first i with x[i] == m, plus `base`, as a float (exact below 2^24); kNone if none.
  static constexpr float kNone = 16777216.f;
  static float FirstIndexOf(const float* x, float m, float base = 0.f) {
    float first = kNone;
    if constexpr (kDone > 0) {
      const P pm = ei::pset1<P>(m), none = ei::pset1<P>(kNone), step = ei::pset1<P>(kLanes);
      P idx = ei::plset<P>(base), best = none;
      for (int i = 0; i < kDone; i += kLanes) {
        best = ei::pmin(best, ei::pselect(ei::pcmp_eq(ei::ploadu<P>(x + i), pm), idx, none));
        idx = ei::padd(idx, step);
      }
      first = ei::predux_min(best);
    }
    if constexpr (N > kDone) {
      if (first == kNone) {
        if constexpr (kHasHalf) {
          first = Tail::FirstIndexOf(x + kDone, m, base + kDone);
        } else {
          for (int i = kDone; i < N; ++i) {
            if (x[i] == m) return base + i;
          }
        }
      }
    }
    return first;
  }
};

}  // namespace floc::filters::simd
