#pragma once
// The drift of velocity Verlet on the packed records: first half kick, drift, Lees-Edwards remap,
// the unwrapped coordinates and the displacement since the list build less the affine one (the
// D of the rebuild rule, neighbor_list.hpp). driftRange is the reference; driftRangeSimd
// (AVX-512) does the same operations in the same order on eight particles at a time, reading and writing eight records with whole-vector loads and stores
// (the compiler's own vectorization of driftRange stores them element by element).
// tests/particle/test_pair_kernel_simd.cpp compares the two bit for bit.
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "particle/neighbor_list.hpp"
#include "particle/simd.hpp"

namespace rheoband::particle {

struct DriftArrays {
  double* records;      // (x, y, vx, vy) per particle
  const double* force;  // (fx, fy) per particle
  double *unwrapX, *unwrapY;
  const double *refX, *refY;  // the list's reference positions (unwrapped)
};
struct DriftParams {
  double dt, half, length, offset, jump, invLength, jumpDt;
  double strain;  // since the list build, after this step
};

// Particles [begin, end); with kPendingKick the deferred closing kick of the last step first
// (the same operations as applying it then). Accumulates the blow-up flag and the largest
// squared displacement since the list build.
// (the loops take the arrays as restrict parameters: they never overlap)
#define RHEOBAND_DRIFT_ARRAYS                                                         \
  double *__restrict records, const double *__restrict force, double *__restrict ux,  \
      double *__restrict uy, const double *__restrict refX, const double *__restrict refY
#define RHEOBAND_DRIFT_ARGS(a) a.records, a.force, a.unwrapX, a.unwrapY, a.refX, a.refY

template <bool kPendingKick>
void driftLoop(RHEOBAND_DRIFT_ARRAYS, const DriftParams& p, std::size_t begin, std::size_t end,
               int& escapedOut, double& maxD2Out) {
  const double dt = p.dt, half = p.half, length = p.length, offset = p.offset, jump = p.jump;
  const double invLength = p.invLength, jumpDt = p.jumpDt;
  const double strain = p.strain, halfLength = 0.5 * p.length;
  int escaped = 0;
  double maxD2 = 0.0;
#pragma omp simd reduction(| : escaped) reduction(max : maxD2)
  for (std::size_t i = begin; i < end; ++i) {
    const double fx = force[2 * i], fy = force[2 * i + 1];
    double vx = records[4 * i + 2], vy = records[4 * i + 3];
    if constexpr (kPendingKick) {
      vx += half * fx;
      vy += half * fy;
    }
    const double vxHalf = vx + half * fx;
    const double vyHalf = vy + half * fy;
    double x = records[4 * i] + dt * vxHalf;
    double y = records[4 * i + 1] + dt * vyHalf;
    const double x0 = x;
    // Lees-Edwards remap: leaving through the top, the particle re-enters as the image below,
    // shifted back by the offset and slower by the velocity jump (LAMMPS "remap v").
    // net crossings of y so far: in the sheared plane the particle streams faster than its
    // image in the cell by that many velocity jumps
    const double images = std::nearbyint(uy[i] * invLength);
    const double crossed = (y >= length ? 1.0 : 0.0) - (y < 0.0 ? 1.0 : 0.0);
    y -= crossed * length;
    x -= crossed * offset;
    uy[i] += crossed * length;
    // after the remap x lies in [-L/2, 3L/2) unless the particle flew half a box in one step
    x -= ((x >= length ? 1.0 : 0.0) - (x < 0.0 ? 1.0 : 0.0)) * length;
    x -= (x >= length ? 1.0 : 0.0) * length;  // -tiny + L rounds to L
    // a particle that left the cell anyway (or became NaN) is a blow-up, reported by the caller
    escaped |= static_cast<int>(!((y >= 0.0) & (y < length) & (x >= 0.0) & (x < length)));
    ux[i] += (x0 - x) + images * jumpDt;
    records[4 * i] = x;
    records[4 * i + 1] = y;
    records[4 * i + 2] = vxHalf - crossed * jump;
    records[4 * i + 3] = vyHalf;
    maxD2 = std::max(maxD2,
                     offFlowDisplacement2(x + ux[i], y + uy[i], refX[i], refY[i], strain, halfLength));
  }
  escapedOut |= escaped;
  maxD2Out = std::max(maxD2Out, maxD2);
}

template <bool kPendingKick>
void driftRange(const DriftArrays& a, const DriftParams& p, std::size_t begin, std::size_t end,
                int& escapedOut, double& maxD2Out) {
  driftLoop<kPendingKick>(RHEOBAND_DRIFT_ARGS(a), p, begin, end, escapedOut, maxD2Out);
}

#if defined(__AVX512F__)
template <bool kPendingKick>
void driftLoopSimd(RHEOBAND_DRIFT_ARRAYS, const DriftParams& p, std::size_t begin,
                   std::size_t end, int& escapedOut, double& maxD2Out) {
  const __m512d dt = _mm512_set1_pd(p.dt), half = _mm512_set1_pd(p.half);
  const __m512d length = _mm512_set1_pd(p.length), offset = _mm512_set1_pd(p.offset);
  const __m512d jump = _mm512_set1_pd(p.jump), invLength = _mm512_set1_pd(p.invLength);
  const __m512d jumpDt = _mm512_set1_pd(p.jumpDt), strain = _mm512_set1_pd(p.strain);
  const __m512d halfLength = _mm512_set1_pd(0.5 * p.length);
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
  // (records of particles 0-1, 2-3, 4-5, 6-7) <-> (x, y, vx, vy of the eight), via unpack
  const __m512i pickLow = _mm512_set_epi64(13, 9, 12, 8, 5, 1, 4, 0);   // x (or y) of 0..7
  const __m512i pickHigh = _mm512_set_epi64(15, 11, 14, 10, 7, 3, 6, 2);  // vx (or vy)
  const __m512i spreadLow = _mm512_set_epi64(11, 9, 3, 1, 10, 8, 2, 0);
  const __m512i spreadHigh = _mm512_set_epi64(15, 13, 7, 5, 14, 12, 6, 4);
  const __m512i evens = _mm512_set_epi64(14, 12, 10, 8, 6, 4, 2, 0);
  const __m512i odds = _mm512_set_epi64(15, 13, 11, 9, 7, 5, 3, 1);
  auto oneWhere = [&](__mmask8 m) { return _mm512_maskz_mov_pd(m, one); };
  __mmask8 escaped = 0;
  __m512d maxD2 = zero;
  std::size_t i = begin;
  for (; i + 8 <= end; i += 8) {
    double* rec = records + 4 * i;
    const __m512d a0 = _mm512_loadu_pd(rec), a1 = _mm512_loadu_pd(rec + 8);
    const __m512d a2 = _mm512_loadu_pd(rec + 16), a3 = _mm512_loadu_pd(rec + 24);
    // unpacklo(a0, a1) = x0 x2 vx0 vx2 x1 x3 vx1 vx3; unpackhi the same for y, vy
    const __m512d l01 = _mm512_unpacklo_pd(a0, a1), h01 = _mm512_unpackhi_pd(a0, a1);
    const __m512d l23 = _mm512_unpacklo_pd(a2, a3), h23 = _mm512_unpackhi_pd(a2, a3);
    const __m512d xr = _mm512_permutex2var_pd(l01, pickLow, l23);
    const __m512d yr = _mm512_permutex2var_pd(h01, pickLow, h23);
    __m512d vx = _mm512_permutex2var_pd(l01, pickHigh, l23);
    __m512d vy = _mm512_permutex2var_pd(h01, pickHigh, h23);
    const __m512d f0 = _mm512_loadu_pd(force + 2 * i), f1 = _mm512_loadu_pd(force + 2 * i + 8);
    const __m512d fx = _mm512_permutex2var_pd(f0, evens, f1);
    const __m512d fy = _mm512_permutex2var_pd(f0, odds, f1);
    if constexpr (kPendingKick) {
      vx = _mm512_add_pd(vx, _mm512_mul_pd(half, fx));
      vy = _mm512_add_pd(vy, _mm512_mul_pd(half, fy));
    }
    const __m512d vxHalf = _mm512_add_pd(vx, _mm512_mul_pd(half, fx));
    const __m512d vyHalf = _mm512_add_pd(vy, _mm512_mul_pd(half, fy));
    __m512d x = _mm512_add_pd(xr, _mm512_mul_pd(dt, vxHalf));
    __m512d y = _mm512_add_pd(yr, _mm512_mul_pd(dt, vyHalf));
    const __m512d x0 = x;
    __m512d uyi = _mm512_loadu_pd(uy + i);
    const __m512d images = _mm512_roundscale_pd(_mm512_mul_pd(uyi, invLength),
                                                _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    const __m512d crossed =
        _mm512_sub_pd(oneWhere(_mm512_cmp_pd_mask(y, length, _CMP_GE_OQ)),
                      oneWhere(_mm512_cmp_pd_mask(y, zero, _CMP_LT_OQ)));
    y = _mm512_sub_pd(y, _mm512_mul_pd(crossed, length));
    x = _mm512_sub_pd(x, _mm512_mul_pd(crossed, offset));
    uyi = _mm512_add_pd(uyi, _mm512_mul_pd(crossed, length));
    const __m512d wrapX = _mm512_sub_pd(oneWhere(_mm512_cmp_pd_mask(x, length, _CMP_GE_OQ)),
                                        oneWhere(_mm512_cmp_pd_mask(x, zero, _CMP_LT_OQ)));
    x = _mm512_sub_pd(x, _mm512_mul_pd(wrapX, length));
    x = _mm512_sub_pd(x, _mm512_mul_pd(oneWhere(_mm512_cmp_pd_mask(x, length, _CMP_GE_OQ)),
                                       length));
    const __mmask8 inside =
        _mm512_cmp_pd_mask(y, zero, _CMP_GE_OQ) & _mm512_cmp_pd_mask(y, length, _CMP_LT_OQ) &
        _mm512_cmp_pd_mask(x, zero, _CMP_GE_OQ) & _mm512_cmp_pd_mask(x, length, _CMP_LT_OQ);
    escaped |= static_cast<__mmask8>(~inside);
    const __m512d moved = _mm512_sub_pd(x0, x);
    const __m512d uxi = _mm512_add_pd(_mm512_loadu_pd(ux + i),
                                      _mm512_add_pd(moved, _mm512_mul_pd(images, jumpDt)));
    _mm512_storeu_pd(ux + i, uxi);
    _mm512_storeu_pd(uy + i, uyi);
    const __m512d vxOut = _mm512_sub_pd(vxHalf, _mm512_mul_pd(crossed, jump));
    // back to records: (x, vx) and (y, vy) interleaved as after the unpacks, then unpacked
    const __m512d xl = _mm512_permutex2var_pd(x, spreadLow, vxOut);
    const __m512d xh = _mm512_permutex2var_pd(x, spreadHigh, vxOut);
    const __m512d yl = _mm512_permutex2var_pd(y, spreadLow, vyHalf);
    const __m512d yh = _mm512_permutex2var_pd(y, spreadHigh, vyHalf);
    _mm512_storeu_pd(rec, _mm512_unpacklo_pd(xl, yl));
    _mm512_storeu_pd(rec + 8, _mm512_unpackhi_pd(xl, yl));
    _mm512_storeu_pd(rec + 16, _mm512_unpacklo_pd(xh, yh));
    _mm512_storeu_pd(rec + 24, _mm512_unpackhi_pd(xh, yh));
    const __m512d refYi = _mm512_loadu_pd(refY + i);
    const __m512d dx = _mm512_sub_pd(
        _mm512_sub_pd(_mm512_add_pd(x, uxi), _mm512_loadu_pd(refX + i)),
        _mm512_mul_pd(strain, _mm512_sub_pd(refYi, halfLength)));
    const __m512d dy = _mm512_sub_pd(_mm512_add_pd(y, uyi), refYi);
    // (a NaN d2 comes with the escape flag: the caller stops the run whatever the maximum)
    maxD2 = _mm512_max_pd(_mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy)), maxD2);
  }
  escapedOut |= static_cast<int>(escaped != 0);
  maxD2Out = std::max(maxD2Out, _mm512_reduce_max_pd(maxD2));
  driftLoop<kPendingKick>(records, force, ux, uy, refX, refY, p, i, end, escapedOut, maxD2Out);
}

template <bool kPendingKick>
void driftRangeSimd(const DriftArrays& a, const DriftParams& p, std::size_t begin,
                    std::size_t end, int& escapedOut, double& maxD2Out) {
  driftLoopSimd<kPendingKick>(RHEOBAND_DRIFT_ARGS(a), p, begin, end, escapedOut, maxD2Out);
}
#endif

// The vectorized drift where the compiler targets AVX-512, the reference elsewhere.
template <bool kPendingKick>
void driftRangeFastest(const DriftArrays& a, const DriftParams& p, std::size_t begin,
                       std::size_t end, int& escapedOut, double& maxD2Out) {
#if defined(__AVX512F__)
  driftRangeSimd<kPendingKick>(a, p, begin, end, escapedOut, maxD2Out);
#else
  driftRange<kPendingKick>(a, p, begin, end, escapedOut, maxD2Out);
#endif
}

}  // namespace rheoband::particle

#undef RHEOBAND_DRIFT_ARRAYS
#undef RHEOBAND_DRIFT_ARGS
