// A small SIMD vocabulary for the QP solvers' raw-loop kernels: four doubles in one AVX
// register (GCC vector extensions, so the code also builds, slower, without AVX), loads and
// stores that need no alignment, a 4x4 transpose, row-loop bodies written once for one row
// (double) and four rows (Vec4), compile-time unrolling, and a branch-free scan for
// non-finite entries. Header-only, inline; included by the Riccati IPM's .cc files only.
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace quadmpc::qp::simd {

constexpr int RoundUp4(int n) { return (n + 3) & ~3; }

using Vec4 = double __attribute__((vector_size(32)));  // one AVX register
inline Vec4 Load4(const double* p) {
  Vec4 v;
  __builtin_memcpy(&v, p, sizeof(v));
  return v;
}
inline void Store4(double* p, Vec4 v) { __builtin_memcpy(p, &v, sizeof(v)); }

// In-register 4×4 transpose: on entry r_c holds column c of a 4×4 block, on exit row c.
using Vec4i = long long __attribute__((vector_size(32)));
inline void Transpose4(Vec4& r0, Vec4& r1, Vec4& r2, Vec4& r3) {
  const Vec4 t0 = __builtin_shuffle(r0, r1, Vec4i{0, 4, 2, 6});  // r0[0] r1[0] r0[2] r1[2]
  const Vec4 t1 = __builtin_shuffle(r0, r1, Vec4i{1, 5, 3, 7});  // r0[1] r1[1] r0[3] r1[3]
  const Vec4 t2 = __builtin_shuffle(r2, r3, Vec4i{0, 4, 2, 6});
  const Vec4 t3 = __builtin_shuffle(r2, r3, Vec4i{1, 5, 3, 7});
  r0 = __builtin_shuffle(t0, t2, Vec4i{0, 1, 4, 5});
  r1 = __builtin_shuffle(t1, t3, Vec4i{0, 1, 4, 5});
  r2 = __builtin_shuffle(t0, t2, Vec4i{2, 3, 6, 7});
  r3 = __builtin_shuffle(t1, t3, Vec4i{2, 3, 6, 7});
}

// Row-loop bodies are written once for T = double (one row) and T = Vec4 (four rows).
template <typename T>
inline T LoadAs(const double* p) {
  if constexpr (std::is_same_v<T, double>) {
    return *p;
  } else {
    return Load4(p);
  }
}
inline void StoreAs(double* p, double v) { *p = v; }
inline void StoreAs(double* p, Vec4 v) { Store4(p, v); }
inline double Max(double a, double b) { return std::max(a, b); }
inline Vec4 Max(Vec4 a, Vec4 b) { return a > b ? a : b; }
inline double Min(double a, double b) { return std::min(a, b); }
inline Vec4 Min(Vec4 a, Vec4 b) { return a < b ? a : b; }
inline double Abs(double a) { return std::abs(a); }
inline Vec4 Abs(Vec4 a) { return a < 0.0 ? -a : a; }
inline double Sum(double a) { return a; }
inline double Sum(Vec4 a) { return (a[0] + a[1]) + (a[2] + a[3]); }
inline double MaxOf(double a) { return a; }
inline double MaxOf(Vec4 a) { return std::max(std::max(a[0], a[1]), std::max(a[2], a[3])); }
inline double MinOf(double a) { return a; }
inline double MinOf(Vec4 a) { return std::min(std::min(a[0], a[1]), std::min(a[2], a[3])); }

// Calls f(std::integral_constant<int, I>{}) for I = B..E-1, unrolled at compile time.
template <int B, int E, typename F>
inline __attribute__((always_inline)) void Unroll(F&& f) {
  if constexpr (B < E) {
    f(std::integral_constant<int, B>{});
    Unroll<B + 1, E>(f);
  }
}

// acc |= the bits of p[i]·0 for i < n, four entries at a time (the tail into lane 0). x·0
// is ±0 for a finite x and NaN for ±Inf or NaN, so an exponent bit of acc is set iff an
// entry is not finite (NonFinite()). Bit operations on vectors, since a floating-point
// sum (the x·0 test of AllFinite) would not vectorise here without -ffast-math.
using Bits4 = unsigned long long __attribute__((vector_size(32)));
inline void OrTimesZero(const double* p, int n, Bits4& acc) {
  const Vec4 zero = {0.0, 0.0, 0.0, 0.0};
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    acc |= reinterpret_cast<Bits4>(Load4(p + i) * zero);
    acc |= reinterpret_cast<Bits4>(Load4(p + i + 4) * zero);
  }
  for (; i + 4 <= n; i += 4) acc |= reinterpret_cast<Bits4>(Load4(p + i) * zero);
  for (; i < n; ++i) {
    unsigned long long b;
    const double z = p[i] * 0.0;
    __builtin_memcpy(&b, &z, sizeof(b));
    acc[0] |= b;
  }
}
inline bool NonFinite(const Bits4& acc) {
  constexpr unsigned long long kExponent = 0x7ff0000000000000ull;
  return (((acc[0] | acc[1]) | (acc[2] | acc[3])) & kExponent) != 0;
}
using Mask4 = decltype(Vec4{} != Vec4{});

}  // namespace quadmpc::qp::simd
