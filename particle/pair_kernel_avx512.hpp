#pragma once
// The pair kernel of pair_forces.hpp written with AVX-512 intrinsics, for the unsampled steps
// (nearly all of them), in two passes. The first reads each particle's record (x, y, vx, vy:
// 32 bytes) with one load, transposes eight of them in registers and keeps only the pairs
// inside the cutoff; the second computes their forces (square root, division) on full vectors.
// A listed pair beyond the cutoff adds an exact zero in the generic kernel, so leaving it out
// changes no sum. Same operations in the same order as the generic kernel (no FMA), same bits:
// tests/particle/test_pair_kernel_simd.cpp compares the two. Compiled only where the compiler
// targets AVX-512 (the engine's files are built with -march=native).
#include "particle/simd.hpp"
#if defined(__AVX512F__)

#include <algorithm>
#include <cstdint>

#include "particle/box_simd.hpp"
#include "particle/potential.hpp"

namespace rheoband::particle {

// The potentials' force(x, invD) on eight lanes: the same operations in the same order.
inline __m512d forceSimd(const HarmonicRepulsion&, __m512d x, __m512d invD) {
  return _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(2.0), _mm512_sub_pd(_mm512_set1_pd(1.0), x)),
                       invD);
}
inline __m512d forceSimd(const SoftAttraction& pot, __m512d x, __m512d invD) {
  const __m512d repulsive = _mm512_mul_pd(
      _mm512_mul_pd(_mm512_set1_pd(2.0), _mm512_sub_pd(_mm512_set1_pd(1.0), x)), invD);
  const __m512d attractive = _mm512_mul_pd(
      _mm512_mul_pd(_mm512_set1_pd(-2.0), _mm512_sub_pd(_mm512_set1_pd(1.0 + 2.0 * pot.u), x)),
      invD);
  const __mmask8 near = _mm512_cmp_pd_mask(x, _mm512_set1_pd(1.0 + pot.u), _CMP_LT_OQ);
  return _mm512_mask_blend_pd(near, attractive, repulsive);
}

// Eight records (x, y, vx, vy) at rec + 4 idx[7 - l], as four vectors of the eight lanes l
// (reversed: selectNearPairs walks backwards).
inline void loadRecordsReversed(const double* rec, const std::int32_t* idx, __m512d& x,
                                __m512d& y, __m512d& vx, __m512d& vy) {
  auto row = [&](int l) {
    return _mm256_load_pd(rec + 4 * static_cast<std::ptrdiff_t>(idx[7 - l]));
  };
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

// Pass 1 of the packed kernel: the pairs [begin, end) of the half list that lie inside the
// cutoff (about a third of the listed ones at the benchmark's state point) go to the chunk's
// near list in decreasing list order: pair index, separation (minimum image) and relative
// velocity (image jump included). Returns their count. rec: the records of all particles,
// 32-byte aligned; pairCount: the length of the whole list (the last vector may not read past
// it). The pairs are read backwards, eight at a time, with the lanes reversed (lane l holds
// pair p + 7 - l): the force pass walks the list backwards chunk by chunk, and a walk that is
// backwards inside each chunk too streams from memory at about three times the rate of one that
// goes forwards inside backward chunks of 8 KB (bench/particle/bench_memory, docs/benchmarks.md).
template <class Input, class Chunk>
std::size_t selectNearPairs(const double* rec, const Input& in, std::size_t begin, std::size_t end,
                            std::size_t pairCount, Chunk& out) {
  const MinimumImageSimd image(in.box);
  const __m512d cut = _mm512_set1_pd(in.cutoffFactor);
  // two sizes: d_ij from the pair's one-byte code and a four-entry table, not an 8-byte stream
  const std::uint8_t* codes = in.pairCode;
  const __m512d codeDiameter =
      codes != nullptr ? _mm512_maskz_loadu_pd(0x0f, in.codeDiameter) : _mm512_setzero_pd();
  const __m512d jump = _mm512_set1_pd(in.jump);
  const __m256i lane = _mm256_set_epi32(0, 1, 2, 3, 4, 5, 6, 7);  // pair p + 7 - l in lane l
  const __m512i reverse = _mm512_set_epi64(0, 1, 2, 3, 4, 5, 6, 7);
  std::int32_t* __restrict nearPair = out.nearPair.data();
  double* __restrict nearDx = out.nearDx.data();
  double* __restrict nearDy = out.nearDy.data();
  double* __restrict nearDvx = out.nearDvx.data();
  double* __restrict nearDvy = out.nearDvy.data();
  double* __restrict nearD = out.nearD.data();
  std::size_t count = 0;
  if (end <= begin) return 0;
  // the vectors start at begin + 8 k, as in a forward walk; the last one may be partial
  for (std::size_t p = begin + (end - 1 - begin) / 8 * 8;; p -= 8) {
    const auto lanes = static_cast<unsigned>(std::min<std::size_t>(8, end - p));
    const auto active = static_cast<__mmask8>(0xffu << (8 - lanes));  // lanes 8 - lanes .. 7
    const std::int32_t* ii = in.first + p;
    const std::int32_t* jj = in.second + p;
    alignas(32) std::int32_t iiLast[8], jjLast[8];
    if (p + 8 > pairCount) {  // the list's last vector: spare lanes repeat its last pair
      for (unsigned l = 0; l < 8; ++l) {
        iiLast[l] = ii[std::min(l, lanes - 1)];
        jjLast[l] = jj[std::min(l, lanes - 1)];
      }
      ii = iiLast;
      jj = jjLast;
    }
    __m512d xi, yi, vxi, vyi, xj, yj, vxj, vyj;
    loadRecordsReversed(rec, ii, xi, yi, vxi, vyi);
    loadRecordsReversed(rec, jj, xj, yj, vxj, vyj);
    const auto listed = static_cast<__mmask8>((1u << lanes) - 1u);  // in list order
    const __m512d dij =
        codes != nullptr
            ? _mm512_permutexvar_pd(
                  _mm512_permutexvar_epi64(
                      reverse, _mm512_cvtepu8_epi64(_mm_loadl_epi64(
                                   reinterpret_cast<const __m128i*>(codes + p)))),
                  codeDiameter)
            : _mm512_permutexvar_pd(reverse,
                                    _mm512_maskz_loadu_pd(listed, in.pairDiameter + p));
    __m512d dx = _mm512_sub_pd(xi, xj), dy = _mm512_sub_pd(yi, yj);
    const __m512d shiftY = image.apply(dx, dy);
    const __m512d r2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
    const __m512d rc = _mm512_mul_pd(cut, dij);
    const __mmask8 inside = _mm512_mask_cmp_pd_mask(active, r2, _mm512_mul_pd(rc, rc), _CMP_LT_OQ);
    if (inside != 0) {
      const __m512d dvx = _mm512_sub_pd(_mm512_sub_pd(vxi, vxj), _mm512_mul_pd(shiftY, jump));
      const __m512d dvy = _mm512_sub_pd(vyi, vyj);
      // compress in registers, then store whole vectors (the arrays have 8 spare slots)
      _mm512_storeu_pd(nearDx + count, _mm512_maskz_compress_pd(inside, dx));
      _mm512_storeu_pd(nearDy + count, _mm512_maskz_compress_pd(inside, dy));
      _mm512_storeu_pd(nearDvx + count, _mm512_maskz_compress_pd(inside, dvx));
      _mm512_storeu_pd(nearDvy + count, _mm512_maskz_compress_pd(inside, dvy));
      _mm512_storeu_pd(nearD + count, _mm512_maskz_compress_pd(inside, dij));
      const __m256i pairIndex =
          _mm256_add_epi32(_mm256_set1_epi32(static_cast<std::int32_t>(p)), lane);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(nearPair + count),
                          _mm256_maskz_compress_epi32(inside, pairIndex));
      count += static_cast<std::size_t>(__builtin_popcount(inside));
    }
    if (p == begin) break;
  }
  return count;
}

// Pass 2: the forces of the chunk's `count` near pairs into out.force (fx, fy of near pair c at
// 2 c, 2 c + 1), with the generic kernel's operations in its order (no FMA): the same bits.
// Returns the smallest r / d_ij among them (the pairs beyond the cutoff have r / d_ij > 1).
template <class Potential, class Chunk>
double nearPairForces(const Potential& pot, double damping, std::size_t count, Chunk& out) {
  const __m512d one = _mm512_set1_pd(1.0);
  const __m512d b = _mm512_set1_pd(damping);
  __m512d minX = one;
  const double* __restrict nearDx = out.nearDx.data();
  const double* __restrict nearDy = out.nearDy.data();
  const double* __restrict nearDvx = out.nearDvx.data();
  const double* __restrict nearDvy = out.nearDvy.data();
  const double* __restrict nearD = out.nearD.data();
  double* __restrict bf = out.force.data();
  const __m512i low = _mm512_set_epi64(11, 3, 10, 2, 9, 1, 8, 0);  // fx0 fy0 ... fx3 fy3
  const __m512i high = _mm512_set_epi64(15, 7, 14, 6, 13, 5, 12, 4);
  for (std::size_t c = 0; c < count; c += 8) {
    const auto lanes = static_cast<unsigned>(std::min<std::size_t>(8, count - c));
    const auto active = static_cast<__mmask8>((1u << lanes) - 1u);
    // spare lanes: a unit separation and diameter, so that nothing below divides by zero
    const __m512d dx = _mm512_mask_loadu_pd(one, active, nearDx + c);
    const __m512d dy = _mm512_maskz_loadu_pd(active, nearDy + c);
    const __m512d dvx = _mm512_maskz_loadu_pd(active, nearDvx + c);
    const __m512d dvy = _mm512_maskz_loadu_pd(active, nearDvy + c);
    const __m512d dij = _mm512_mask_loadu_pd(one, active, nearD + c);
    // the generic kernel's arithmetic, term by term (every pair here is inside the cutoff)
    const __m512d r2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
    const __m512d r = _mm512_sqrt_pd(r2);
    const __m512d invRD = _mm512_div_pd(one, _mm512_mul_pd(r, dij));
    const __m512d invR = _mm512_mul_pd(invRD, dij);
    const __m512d invD = _mm512_mul_pd(invRD, r);
    const __m512d x = _mm512_mul_pd(r, invD);
    const __mmask8 overlap = _mm512_cmp_pd_mask(x, one, _CMP_LT_OQ);
    const __m512d dampingForce = _mm512_maskz_mov_pd(
        overlap,
        _mm512_mul_pd(
            _mm512_mul_pd(b, _mm512_add_pd(_mm512_mul_pd(dvx, dx), _mm512_mul_pd(dvy, dy))), invR));
    const __m512d fOverR =
        _mm512_mul_pd(_mm512_sub_pd(forceSimd(pot, x, invD), dampingForce), invR);
    // std::min(minX, x): x where x < minX
    minX = _mm512_mask_mov_pd(minX, _mm512_cmp_pd_mask(x, minX, _CMP_LT_OQ) & active, x);
    const __m512d fx = _mm512_mul_pd(fOverR, dx), fy = _mm512_mul_pd(fOverR, dy);
    // interleaved (fx, fy) per pair: lanes 2 l and 2 l + 1 of the two stores hold pair l
    const unsigned doubles = 2 * lanes;
    const auto first = static_cast<__mmask8>((1u << std::min(doubles, 8u)) - 1u);
    const auto second = static_cast<__mmask8>((1u << (doubles > 8u ? doubles - 8u : 0u)) - 1u);
    _mm512_mask_storeu_pd(bf + 2 * c, first, _mm512_permutex2var_pd(fx, low, fy));
    _mm512_mask_storeu_pd(bf + 2 * c + 8, second, _mm512_permutex2var_pd(fx, high, fy));
  }
  return _mm512_reduce_min_pd(minX);
}

}  // namespace rheoband::particle
#endif
