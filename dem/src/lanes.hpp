#pragma once
// The discs of one block of neighbour slots (state.hpp: kLanes discs) taken together. With
// AVX-512 one register holds a quantity of all eight (VectorLanes); elsewhere the block's discs
// run one after another (ScalarLanes). The force and step kernels (forces.hpp, integrator.cpp)
// are written once over either: loads and stores of kWidth consecutive discs' values (x y
// interleaved for vectors of the plane), the partners' positions gathered through the slots'
// indices, arithmetic by the usual operators, comparisons to masks, selection, sqrt.
// Both run the same IEEE operations in the same order (whether a*b + c becomes one FMA is the
// compiler's choice, per build); `Lanes` is the one in use.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

#include "dem/force_law.hpp"

#if defined(__AVX512F__) && defined(__AVX512DQ__) && defined(__AVX512BW__) && \
    defined(__AVX512VL__) && defined(__BMI2__)
#include <immintrin.h>
#define TRIDEM_VECTOR_LANES 1
#endif

namespace tridem::dem {

struct ScalarLanes : ScalarMath {
  static constexpr int kWidth = 1;
  static Mask lanes(int count) { return count > 0; }
  static Real broadcast(double a) { return a; }
  static Real load(const double* p, Mask) { return *p; }
  static Real load(const double* p) { return *p; }
  static void store(double* p, Real v, Mask m) {
    if (m) *p = v;
  }
  static void load_xy(const double* xy, Mask, Real& x, Real& y) {
    x = xy[0];
    y = xy[1];
  }
  static void store_xy(double* xy, Real x, Real y, Mask m) {
    if (m) {
      xy[0] = x;
      xy[1] = y;
    }
  }
  static void gather_xy(const double* xy, const int* j, Real& x, Real& y) {
    x = xy[2 * *j];
    y = xy[2 * *j + 1];
  }
  // a small table of values looked up by index (lookup)
  struct Table {
    const double* values;
  };
  static Table table(const double* values, int) { return {values}; }
  static Real lookup(const Table& t, const std::int32_t* index, Mask m) {
    return m ? t.values[*index] : 0.0;
  }
  static Mask kind_is(const std::int8_t* kind, std::int8_t k, Mask m) { return m && *kind == k; }
  static Mask not_equal(Real a, Real b) { return a != b; }
  static bool any(Mask m) { return m; }
  static Real sqrt(Real a) { return std::sqrt(a); }
  static Real max(Real a, Real b) { return std::max(a, b); }
  static Real abs(Real a) { return std::abs(a); }
  // The larger of two values >= +0 or NaN, compared as unsigned bit patterns: the order of the
  // doubles for those >= +0, and every NaN, whatever its sign bit, above +inf, so that a NaN is
  // never dropped (max() drops one; the displacement test, docs/dem.md "Blow-up").
  static Real max_nonnegative(Real a, Real b) {
    return std::bit_cast<std::uint64_t>(a) >= std::bit_cast<std::uint64_t>(b) ? a : b;
  }
  // The largest lane by max_nonnegative's order, +inf if it is a NaN.
  static double largest(Real a) {
    return std::isnan(a) ? std::numeric_limits<double>::infinity() : a;
  }
};

#ifdef TRIDEM_VECTOR_LANES
struct VectorLanes {
  static constexpr int kWidth = 8;
  typedef double Real __attribute__((vector_size(64)));  // + - * / act lane by lane (GCC, Clang)
  using Mask = __mmask8;
  static Mask lanes(int count) { return static_cast<Mask>(count >= 8 ? 0xFF : (1u << count) - 1u); }
  static Real zero() { return _mm512_setzero_pd(); }
  static Real broadcast(double a) { return _mm512_set1_pd(a); }
  static Real load(const double* p, Mask m) { return _mm512_maskz_loadu_pd(m, p); }
  static Real load(const double* p) { return _mm512_loadu_pd(p); }
  static void store(double* p, Real v, Mask m) { _mm512_mask_storeu_pd(p, m, v); }
  // lane l's two elements of an x y interleaved array
  static __mmask16 pairs(Mask m) { return static_cast<__mmask16>(_pdep_u32(m, 0x5555u) * 3u); }
  static void load_xy(const double* xy, Mask m, Real& x, Real& y) {
    const __mmask16 e = pairs(m);
    const Real lo = _mm512_maskz_loadu_pd(static_cast<Mask>(e), xy);
    const Real hi = _mm512_maskz_loadu_pd(static_cast<Mask>(e >> 8), xy + 8);
    x = _mm512_permutex2var_pd(lo, _mm512_setr_epi64(0, 2, 4, 6, 8, 10, 12, 14), hi);
    y = _mm512_permutex2var_pd(lo, _mm512_setr_epi64(1, 3, 5, 7, 9, 11, 13, 15), hi);
  }
  static void store_xy(double* xy, Real x, Real y, Mask m) {
    const __mmask16 e = pairs(m);
    _mm512_mask_storeu_pd(
        xy, static_cast<Mask>(e),
        _mm512_permutex2var_pd(x, _mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11), y));
    _mm512_mask_storeu_pd(
        xy + 8, static_cast<Mask>(e >> 8),
        _mm512_permutex2var_pd(x, _mm512_setr_epi64(4, 12, 5, 13, 6, 14, 7, 15), y));
  }
  static void gather_xy(const double* xy, const int* j, Real& x, Real& y) {
    // eight 16-byte loads: faster here than two vgatherdpd (docs/dem.md, Speed)
    auto pair = [&](int l) { return _mm_loadu_pd(xy + 2 * j[l]); };
    __m512d lo = _mm512_castpd128_pd512(pair(0)), hi = _mm512_castpd128_pd512(pair(4));
    lo = _mm512_insertf64x2(lo, pair(1), 1);
    hi = _mm512_insertf64x2(hi, pair(5), 1);
    lo = _mm512_insertf64x2(lo, pair(2), 2);
    hi = _mm512_insertf64x2(hi, pair(6), 2);
    lo = _mm512_insertf64x2(lo, pair(3), 3);
    hi = _mm512_insertf64x2(hi, pair(7), 3);
    x = _mm512_permutex2var_pd(lo, _mm512_setr_epi64(0, 2, 4, 6, 8, 10, 12, 14), hi);
    y = _mm512_permutex2var_pd(lo, _mm512_setr_epi64(1, 3, 5, 7, 9, 11, 13, 15), hi);
  }
  // A table of values (at least 16, State: padded to kMassTableMin), its first 16 in two
  // registers. lookup: values[index[l]] of the valid lanes, 0 elsewhere, by one two-register
  // permute when the table has at most 16 entries, by a gather beyond.
  struct Table {
    Real lo, hi;
    const double* values;
    int entries;
  };
  static Table table(const double* values, int entries) {
    return {_mm512_loadu_pd(values), _mm512_loadu_pd(values + 8), values, entries};
  }
  static Real lookup(const Table& t, const std::int32_t* index, Mask m) {
    const __m256i k = _mm256_maskz_loadu_epi32(m, index);
    if (t.entries <= 16) [[likely]]
      return _mm512_maskz_permutex2var_pd(m, t.lo, _mm512_maskz_cvtepi32_epi64(m, k), t.hi);
    return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), m, k, t.values, 8);
  }
  static Mask kind_is(const std::int8_t* kind, std::int8_t k, Mask m) {
    const __m128i v = _mm_maskz_loadu_epi8(m, kind);
    return static_cast<Mask>(_mm_mask_cmpeq_epi8_mask(m, v, _mm_set1_epi8(k)));
  }
  static Mask greater(Real a, Real b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
  static Mask less(Real a, Real b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
  static Mask not_equal(Real a, Real b) { return _mm512_cmp_pd_mask(a, b, _CMP_NEQ_UQ); }
  static Real select(Mask m, Real a, Real b) { return _mm512_mask_blend_pd(m, b, a); }
  static bool any(Mask m) { return m != 0; }
  // maskz forms: the plain ones pass _mm512_undefined_pd(), which GCC 12 -Wmaybe-uninitialized
  // flags
  static Real sqrt(Real a) { return _mm512_maskz_sqrt_pd(0xFF, a); }
  static Real max(Real a, Real b) { return _mm512_maskz_max_pd(0xFF, a, b); }
  static Real abs(Real a) { return _mm512_abs_pd(a); }
  // ScalarLanes::max_nonnegative lane by lane: one unsigned 64-bit max, as cheap as max().
  static Real max_nonnegative(Real a, Real b) {
    return _mm512_castsi512_pd(_mm512_max_epu64(_mm512_castpd_si512(a), _mm512_castpd_si512(b)));
  }
  static double largest(Real a) {
    std::uint64_t v[kWidth];
    _mm512_storeu_si512(v, _mm512_castpd_si512(a));
    return ScalarLanes::largest(std::bit_cast<double>(*std::max_element(v, v + kWidth)));
  }
};
using Lanes = VectorLanes;
#else
using Lanes = ScalarLanes;
#endif

}  // namespace tridem::dem
