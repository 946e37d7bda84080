#pragma once
// The pair kernel of pair_forces.hpp written with AVX-512 intrinsics, for the unsampled steps
// (nearly all of them). The generic kernel gathers ten doubles per pair; this one reads each
// particle's record (x, y, vx, vy: 32 bytes) with one load and transposes eight of them in
// registers. Same operations in the same order as the generic kernel (no FMA), so the same bits:
// tests/particle/test_pair_kernel_simd.cpp compares the two. Compiled only where the compiler
// targets AVX-512 (the engine's files are built with -march=native).
#include "particle/simd.hpp"
#if defined(__AVX512F__)

#include <algorithm>
#include <cstdint>

#include "particle/potential.hpp"

namespace rheoband::particle {

// The potentials' force(x, invD) on eight lanes: the same operations in the same order.
inline __m512d forceSimd(const HarmonicRepulsion&, __m512d x, __m512d invD) {
  return _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(2.0), _mm512_sub_pd(_mm512_set1_pd(1.0), x)), invD);
}
inline __m512d forceSimd(const SoftAttraction& pot, __m512d x, __m512d invD) {
  const __m512d repulsive =
      _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(2.0), _mm512_sub_pd(_mm512_set1_pd(1.0), x)), invD);
  const __m512d attractive = _mm512_mul_pd(
      _mm512_mul_pd(_mm512_set1_pd(-2.0), _mm512_sub_pd(_mm512_set1_pd(1.0 + 2.0 * pot.u), x)), invD);
  const __mmask8 near = _mm512_cmp_pd_mask(x, _mm512_set1_pd(1.0 + pot.u), _CMP_LT_OQ);
  return _mm512_mask_blend_pd(near, attractive, repulsive);
}

// Eight records (x, y, vx, vy) at rec + 4 idx[l], as four vectors of the eight lanes.
inline void loadRecords(const double* rec, const std::int32_t* idx, __m512d& x, __m512d& y,
                        __m512d& vx, __m512d& vy) {
  auto row = [&](int l) { return _mm256_load_pd(rec + 4 * static_cast<std::ptrdiff_t>(idx[l])); };
  auto both = [&](int lo, int hi) {  // row lo in lanes 0-3, row hi in lanes 4-7
    return _mm512_insertf64x4(_mm512_castpd256_pd512(row(lo)), row(hi), 1);
  };
  const __m512d a0 = both(0, 4), a1 = both(1, 5), a2 = both(2, 6), a3 = both(3, 7);
  const __m512d t0 = _mm512_unpacklo_pd(a0, a1);  // x0 x1 vx0 vx1 | x4 x5 vx4 vx5
  const __m512d t1 = _mm512_unpackhi_pd(a0, a1);  // y0 y1 vy0 vy1 | y4 y5 vy4 vy5
  const __m512d t2 = _mm512_unpacklo_pd(a2, a3);  // x2 x3 vx2 vx3 | x6 x7 vx6 vx7
  const __m512d t3 = _mm512_unpackhi_pd(a2, a3);
  const __m512i even = _mm512_set_epi64(13, 12, 5, 4, 9, 8, 1, 0);
  const __m512i odd = _mm512_set_epi64(15, 14, 7, 6, 11, 10, 3, 2);
  x = _mm512_permutex2var_pd(t0, even, t2);
  vx = _mm512_permutex2var_pd(t0, odd, t2);
  y = _mm512_permutex2var_pd(t1, even, t3);
  vy = _mm512_permutex2var_pd(t1, odd, t3);
}

// Pairs [begin, end) into out[p - begin] (forces only); returns the smallest r / d_ij seen.
// rec: the records of all particles, 32-byte aligned.
template <class Potential, class Input, class Chunk>
double pairKernelAvx512(const Potential& pot, const double* rec, const Input& in,
                        std::size_t begin, std::size_t end, Chunk& out) {
  const __m512d one = _mm512_set1_pd(1.0);
  const __m512d length = _mm512_set1_pd(in.box.length());
  const __m512d half = _mm512_set1_pd(0.5 * in.box.length());
  const __m512d minusHalf = _mm512_set1_pd(-(0.5 * in.box.length()));
  const __m512d offset = _mm512_set1_pd(in.box.wrappedOffset());
  const __m512d cut = _mm512_set1_pd(in.cutoffFactor), b = _mm512_set1_pd(in.damping);
  const __m512d jump = _mm512_set1_pd(in.jump);
  __m512d minX = one;
  double* __restrict bf = out.force.data();
  const __m512i low = _mm512_set_epi64(11, 3, 10, 2, 9, 1, 8, 0);  // fx0 fy0 ... fx3 fy3
  const __m512i high = _mm512_set_epi64(15, 7, 14, 6, 13, 5, 12, 4);
  for (std::size_t p = begin; p < end; p += 8) {
    const auto lanes = static_cast<unsigned>(std::min<std::size_t>(8, end - p));
    const auto active = static_cast<__mmask8>((1u << lanes) - 1u);
    std::int32_t ii[8], jj[8];
    for (unsigned l = 0; l < 8; ++l) {  // spare lanes repeat the last pair
      const std::size_t q = p + std::min(l, lanes - 1);
      ii[l] = in.first[q];
      jj[l] = in.second[q];
    }
    __m512d xi, yi, vxi, vyi, xj, yj, vxj, vyj;
    loadRecords(rec, ii, xi, yi, vxi, vyi);
    loadRecords(rec, jj, xj, yj, vxj, vyj);
    const __m512d dij = _mm512_mask_loadu_pd(one, active, in.pairDiameter + p);
    // LeesEdwardsBox::minimumImage
    __m512d dx = _mm512_sub_pd(xi, xj), dy = _mm512_sub_pd(yi, yj);
    const __m512d shiftY =
        _mm512_sub_pd(_mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dy, half, _CMP_GT_OQ), one),
                      _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dy, minusHalf, _CMP_LT_OQ), one));
    dy = _mm512_sub_pd(dy, _mm512_mul_pd(shiftY, length));
    dx = _mm512_sub_pd(dx, _mm512_mul_pd(shiftY, offset));
    const __m512d shiftX =
        _mm512_sub_pd(_mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dx, half, _CMP_GT_OQ), one),
                      _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dx, minusHalf, _CMP_LT_OQ), one));
    dx = _mm512_sub_pd(dx, _mm512_mul_pd(shiftX, length));
    // the generic kernel's arithmetic, term by term
    const __m512d r2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
    const __m512d rc = _mm512_mul_pd(cut, dij);
    const __mmask8 inside = _mm512_cmp_pd_mask(r2, _mm512_mul_pd(rc, rc), _CMP_LT_OQ);
    const __m512d r = _mm512_sqrt_pd(r2);
    const __m512d invRD = _mm512_div_pd(one, _mm512_mul_pd(r, dij));
    const __m512d invR = _mm512_mul_pd(invRD, dij);
    const __m512d invD = _mm512_mul_pd(invRD, r);
    const __m512d x = _mm512_mul_pd(r, invD);
    const __mmask8 overlap = _mm512_cmp_pd_mask(x, one, _CMP_LT_OQ);
    const __m512d dvx = _mm512_sub_pd(_mm512_sub_pd(vxi, vxj), _mm512_mul_pd(shiftY, jump));
    const __m512d dvy = _mm512_sub_pd(vyi, vyj);
    const __m512d damping = _mm512_maskz_mov_pd(
        overlap,
        _mm512_mul_pd(_mm512_mul_pd(b, _mm512_add_pd(_mm512_mul_pd(dvx, dx), _mm512_mul_pd(dvy, dy))),
                      invR));
    const __m512d fOverR =
        _mm512_maskz_mov_pd(inside, _mm512_mul_pd(_mm512_sub_pd(forceSimd(pot, x, invD), damping), invR));
    // std::min(minX, x): x where x < minX
    minX = _mm512_mask_mov_pd(minX, _mm512_cmp_pd_mask(x, minX, _CMP_LT_OQ) & active, x);
    const __m512d fx = _mm512_mul_pd(fOverR, dx), fy = _mm512_mul_pd(fOverR, dy);
    // interleaved (fx, fy) per pair: lanes 2 l and 2 l + 1 of the two stores hold pair l
    const unsigned doubles = 2 * lanes;
    const auto first = static_cast<__mmask8>((1u << std::min(doubles, 8u)) - 1u);
    const auto second = static_cast<__mmask8>((1u << (doubles > 8u ? doubles - 8u : 0u)) - 1u);
    _mm512_mask_storeu_pd(bf + 2 * (p - begin), first, _mm512_permutex2var_pd(fx, low, fy));
    _mm512_mask_storeu_pd(bf + 2 * (p - begin) + 8, second, _mm512_permutex2var_pd(fx, high, fy));
  }
  return _mm512_reduce_min_pd(minX);
}

}  // namespace rheoband::particle
#endif
