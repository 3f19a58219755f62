// Copyright (c) 2026 Whisker Weaving contributors.
// SPDX-License-Identifier: GPL-3.0-or-later
#ifndef CGAL_WHISKER_WEAVING_INTERNAL_SIMD_H
#define CGAL_WHISKER_WEAVING_INTERNAL_SIMD_H

/// \file simd.h
/// Run-time choice of the AVX2 versions of the two energy kernels
/// (`qo_hex_lanes_avx2()`, `untangle_hex_avx2()`) and the 8-lane type they
/// are written with. The build keeps the default flags (SSE2 on x86-64): the
/// AVX2 functions carry `__attribute__((target("avx2")))` and are called only
/// when `has_avx2()` says the CPU has AVX2. They perform the same IEEE
/// operations in the same order per lane as the Eigen kernels they copy
/// (`target("avx2")` does not enable FMA, so nothing is contracted), hence
/// the same doubles: the mesh does not depend on the machine.
///
/// `CGAL_WHISKER_WEAVING_AVX2_KERNELS` is defined when the AVX2 functions are
/// compiled: GCC or Clang on x86-64, unless `CGAL_WHISKER_WEAVING_NO_AVX2`
/// is defined (then only the portable kernels are compiled), and not when the
/// build itself already enables AVX (Eigen then uses 4-double packets in the
/// portable kernels anyway) or FMA (the compiler could then contract the
/// portable and the AVX2 kernels differently).

#if !defined(CGAL_WHISKER_WEAVING_NO_AVX2) && defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && \
    !defined(__AVX__) && !defined(__FMA__)
#define CGAL_WHISKER_WEAVING_AVX2_KERNELS 1
#include <immintrin.h>
#endif

namespace CGAL {
namespace Whisker_weaving {
namespace internal {

/// True when the AVX2 kernels are compiled and the CPU (and the OS, which
/// must save the YMM registers: libgcc's check includes it) supports AVX2.
/// Asked once, then cached.
inline bool has_avx2() {
#ifdef CGAL_WHISKER_WEAVING_AVX2_KERNELS
  static const bool yes = [] {
    __builtin_cpu_init();  // harmless when libgcc's constructor already ran
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return yes;
#else
  return false;
#endif
}

#ifdef CGAL_WHISKER_WEAVING_AVX2_KERNELS

/// The attributes of every function of the AVX2 kernels' helpers: compiled
/// for AVX2 (not FMA) and always inlined into the AVX2 kernels, which are the
/// only callers (a lambda would not inherit the target: the kernels use none)
#define CGAL_WHISKER_WEAVING_AVX2_INLINE __attribute__((target("avx2"), always_inline)) inline

namespace simd {

/// Eight doubles in two AVX registers (lanes 0-3, 4-7): what
/// `Eigen::Array<double, 8, 1>` is in the portable kernels. Every operator is
/// the one IEEE operation per lane, with the operands in the order written
/// (a scalar operand is broadcast where it stands), so an expression gives
/// the doubles the same expression gives on Eigen arrays.
struct V8 {
  __m256d lo, hi;
};

/// 8 doubles from memory (unaligned)
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 load(const double* p) { return {_mm256_loadu_pd(p), _mm256_loadu_pd(p + 4)}; }
/// the 8 lanes into memory (unaligned)
CGAL_WHISKER_WEAVING_AVX2_INLINE void store(const V8& v, double* p) {
  _mm256_storeu_pd(p, v.lo);
  _mm256_storeu_pd(p + 4, v.hi);
}
/// the scalar s in the 8 lanes
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 broadcast(double s) { return {_mm256_set1_pd(s), _mm256_set1_pd(s)}; }

/// lane-wise a + b
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 operator+(const V8& a, const V8& b) {
  return {_mm256_add_pd(a.lo, b.lo), _mm256_add_pd(a.hi, b.hi)};
}
/// lane-wise a - b
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 operator-(const V8& a, const V8& b) {
  return {_mm256_sub_pd(a.lo, b.lo), _mm256_sub_pd(a.hi, b.hi)};
}
/// lane-wise a * b
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 operator*(const V8& a, const V8& b) {
  return {_mm256_mul_pd(a.lo, b.lo), _mm256_mul_pd(a.hi, b.hi)};
}
/// lane-wise a / b (a true division, as Eigen's)
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 operator/(const V8& a, const V8& b) {
  return {_mm256_div_pd(a.lo, b.lo), _mm256_div_pd(a.hi, b.hi)};
}
/// s + b in every lane
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 operator+(double s, const V8& b) { return broadcast(s) + b; }
/// a + s in every lane
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 operator+(const V8& a, double s) { return a + broadcast(s); }
/// s - b in every lane
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 operator-(double s, const V8& b) { return broadcast(s) - b; }
/// a - s in every lane
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 operator-(const V8& a, double s) { return a - broadcast(s); }
/// s * b in every lane
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 operator*(double s, const V8& b) { return broadcast(s) * b; }
/// a * s in every lane
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 operator*(const V8& a, double s) { return a * broadcast(s); }
/// s / b in every lane
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 operator/(double s, const V8& b) { return broadcast(s) / b; }
/// a / s in every lane
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 operator/(const V8& a, double s) { return a / broadcast(s); }
/// lane-wise correctly rounded square root (Eigen's `.sqrt()`)
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 sqrt(const V8& a) { return {_mm256_sqrt_pd(a.lo), _mm256_sqrt_pd(a.hi)}; }

/// Lane-wise a > b as a mask (all bits set where true); false where a lane
/// is NaN, as the C++ comparison
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 greater(const V8& a, const V8& b) {
  return {_mm256_cmp_pd(a.lo, b.lo, _CMP_GT_OQ), _mm256_cmp_pd(a.hi, b.hi, _CMP_GT_OQ)};
}
/// lane-wise a >= b as a mask; false where a lane is NaN, as the C++ comparison
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 greater_equal(const V8& a, const V8& b) {
  return {_mm256_cmp_pd(a.lo, b.lo, _CMP_GE_OQ), _mm256_cmp_pd(a.hi, b.hi, _CMP_GE_OQ)};
}
/// lane-wise "and" of two masks
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 both(const V8& a, const V8& b) {
  return {_mm256_and_pd(a.lo, b.lo), _mm256_and_pd(a.hi, b.hi)};
}
/// true when every lane of the mask m is true (Eigen's `.all()`)
CGAL_WHISKER_WEAVING_AVX2_INLINE bool all(const V8& m) {
  return (_mm256_movemask_pd(m.lo) & _mm256_movemask_pd(m.hi)) == 0xF;
}
/// lane-wise `m ? a : b` for a mask m (Eigen's `m.select(a, b)`)
CGAL_WHISKER_WEAVING_AVX2_INLINE V8 select(const V8& m, const V8& a, const V8& b) {
  return {_mm256_blendv_pd(b.lo, a.lo, m.lo), _mm256_blendv_pd(b.hi, a.hi, m.hi)};
}

}  // namespace simd

#endif  // CGAL_WHISKER_WEAVING_AVX2_KERNELS

}  // namespace internal
}  // namespace Whisker_weaving
}  // namespace CGAL

#endif  // CGAL_WHISKER_WEAVING_INTERNAL_SIMD_H
