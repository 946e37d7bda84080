// The AVX-512 path of simd_kernels.hpp (built with -mavx512f -mavx512vl; run only where cpuid
// reports both), eight pairs or particles per vector. The pair kernel reads each particle's
// record (x, y, vx, vy: 32 bytes) with one load, transposes eight of them in registers and keeps
// only the pairs inside the cutoff (compress stores); the force pass then computes their forces
// (square root, division) on full vectors. Same operations in the same order as the scalar path
// (no FMA), so the same bits.
#include "particle/simd.hpp"

#include <algorithm>
#include <cstdint>

#include "particle/drift.hpp"
#include "particle/potential.hpp"
#include "particle/simd_kernels.hpp"

namespace rheoband::particle {

namespace {

// LeesEdwardsBox::minimumImage on eight lanes: the same operations in the same order.
struct MinimumImageSimd {
  __m512d length, half, minusHalf, offset, one;
  explicit MinimumImageSimd(const LeesEdwardsBox& box)
      : length(_mm512_set1_pd(box.length())),
        half(_mm512_set1_pd(0.5 * box.length())),
        minusHalf(_mm512_set1_pd(-(0.5 * box.length()))),
        offset(_mm512_set1_pd(box.wrappedOffset())),
        one(_mm512_set1_pd(1.0)) {}
  // (dx, dy) = r_i - r_j in, nearest-image separation out; returns the y image shift (+1, 0, -1)
  __m512d apply(__m512d& dx, __m512d& dy) const {
    const __m512d shiftY =
        _mm512_sub_pd(_mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dy, half, _CMP_GT_OQ), one),
                      _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dy, minusHalf, _CMP_LT_OQ), one));
    dy = _mm512_sub_pd(dy, _mm512_mul_pd(shiftY, length));
    dx = _mm512_sub_pd(dx, _mm512_mul_pd(shiftY, offset));
    const __m512d shiftX =
        _mm512_sub_pd(_mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dx, half, _CMP_GT_OQ), one),
                      _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dx, minusHalf, _CMP_LT_OQ), one));
    dx = _mm512_sub_pd(dx, _mm512_mul_pd(shiftX, length));
    return shiftY;
  }
};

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
std::size_t selectNearPairsAvx512(const NearPairInput& in, std::size_t begin, std::size_t end,
                                  const NearPairs& out) {
  const double* rec = in.records;
  const std::size_t pairCount = in.pairCount;
  const MinimumImageSimd image(in.box);
  const __m512d cut = _mm512_set1_pd(in.cutoffFactor);
  // two sizes: d_ij from the pair's one-byte code and a four-entry table, not an 8-byte stream
  const std::uint8_t* codes = in.pairCode;
  const __m512d codeDiameter =
      codes != nullptr ? _mm512_maskz_loadu_pd(0x0f, in.codeDiameter) : _mm512_setzero_pd();
  const __m512d jump = _mm512_set1_pd(in.jump);
  const __m256i lane = _mm256_set_epi32(0, 1, 2, 3, 4, 5, 6, 7);  // pair p + 7 - l in lane l
  const __m512i reverse = _mm512_set_epi64(0, 1, 2, 3, 4, 5, 6, 7);
  std::int32_t* __restrict nearPair = out.pair;
  double* __restrict nearDx = out.dx;
  double* __restrict nearDy = out.dy;
  double* __restrict nearDvx = out.dvx;
  double* __restrict nearDvy = out.dvy;
  double* __restrict nearD = out.d;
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
template <class Potential>
double nearPairForcesAvx512(const Potential& pot, double damping, std::size_t count,
                            const NearPairs& out, double* __restrict bf) {
  const __m512d one = _mm512_set1_pd(1.0);
  const __m512d b = _mm512_set1_pd(damping);
  __m512d minX = one;
  const double* __restrict nearDx = out.dx;
  const double* __restrict nearDy = out.dy;
  const double* __restrict nearDvx = out.dvx;
  const double* __restrict nearDvy = out.dvy;
  const double* __restrict nearD = out.d;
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

// Two passes: the near pairs selected (compress stores), then their forces on full vectors.
template <class Potential>
std::size_t pairForcesAvx512(const Potential& pot, double damping, const NearPairInput& in,
                             std::size_t begin, std::size_t end, const NearPairs& scratch,
                             double* force, double& minX) {
  const std::size_t near = selectNearPairsAvx512(in, begin, end, scratch);
  minX = std::min(minX, nearPairForcesAvx512(pot, damping, near, scratch, force));
  for (std::size_t c = 0; c < near; ++c) {  // list indices to particles
    scratch.first[c] = in.first[scratch.pair[c]];
    scratch.second[c] = in.second[scratch.pair[c]];
  }
  return near;
}
std::size_t repulsivePairsAvx512(double damping, const NearPairInput& in, std::size_t begin,
                                 std::size_t end, const NearPairs& scratch, double* force,
                                 double& minX) {
  return pairForcesAvx512(HarmonicRepulsion{}, damping, in, begin, end, scratch, force, minX);
}
std::size_t attractivePairsAvx512(double u, double damping, const NearPairInput& in,
                                  std::size_t begin, std::size_t end, const NearPairs& scratch,
                                  double* force, double& minX) {
  return pairForcesAvx512(SoftAttraction{u}, damping, in, begin, end, scratch, force, minX);
}

template <bool kPendingKick>
DriftRecordsResult driftRecordsAvx512(double* __restrict records, const double* __restrict force,
                                      const DriftParams& p, std::size_t begin, std::size_t end,
                                      DriftEvent* __restrict events) {
  std::size_t eventCount = 0;
  const __m512d dt = _mm512_set1_pd(p.dt), half = _mm512_set1_pd(p.half);
  const __m512d length = _mm512_set1_pd(p.length), offset = _mm512_set1_pd(p.offset);
  const __m512d jump = _mm512_set1_pd(p.jump), rate = _mm512_set1_pd(p.rate);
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
  __m512d maxW2 = zero;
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
    const __m512d wx = _mm512_sub_pd(vxHalf, _mm512_mul_pd(rate, _mm512_sub_pd(yr, halfLength)));
    maxW2 = _mm512_max_pd(_mm512_add_pd(_mm512_mul_pd(wx, wx), _mm512_mul_pd(vyHalf, vyHalf)),
                          maxW2);
    __m512d x = _mm512_add_pd(xr, _mm512_mul_pd(dt, vxHalf));
    __m512d y = _mm512_add_pd(yr, _mm512_mul_pd(dt, vyHalf));
    const __m512d x0 = x;
    const __m512d crossed =
        _mm512_sub_pd(oneWhere(_mm512_cmp_pd_mask(y, length, _CMP_GE_OQ)),
                      oneWhere(_mm512_cmp_pd_mask(y, zero, _CMP_LT_OQ)));
    y = _mm512_sub_pd(y, _mm512_mul_pd(crossed, length));
    x = _mm512_sub_pd(x, _mm512_mul_pd(crossed, offset));
    const __m512d wrapX = _mm512_sub_pd(oneWhere(_mm512_cmp_pd_mask(x, length, _CMP_GE_OQ)),
                                        oneWhere(_mm512_cmp_pd_mask(x, zero, _CMP_LT_OQ)));
    x = _mm512_sub_pd(x, _mm512_mul_pd(wrapX, length));
    x = _mm512_sub_pd(x, _mm512_mul_pd(oneWhere(_mm512_cmp_pd_mask(x, length, _CMP_GE_OQ)),
                                       length));
    const __mmask8 inside =
        _mm512_cmp_pd_mask(y, zero, _CMP_GE_OQ) & _mm512_cmp_pd_mask(y, length, _CMP_LT_OQ) &
        _mm512_cmp_pd_mask(x, zero, _CMP_GE_OQ) & _mm512_cmp_pd_mask(x, length, _CMP_LT_OQ);
    escaped |= static_cast<__mmask8>(~inside);
    // rare: a crossing or a wrap (or a NaN, which is also an escape)
    const __mmask8 event = _mm512_cmp_pd_mask(crossed, zero, _CMP_NEQ_OQ) |
                           _mm512_cmp_pd_mask(x0, x, _CMP_NEQ_UQ);
    if (event != 0) {
      alignas(64) double moved[8], crossings[8];
      _mm512_store_pd(moved, _mm512_sub_pd(x0, x));
      _mm512_store_pd(crossings, crossed);
      for (unsigned lane = 0; lane < 8; ++lane) {
        if ((event >> lane) & 1u) {
          events[eventCount++] = {static_cast<std::int32_t>(i + lane), moved[lane],
                                  crossings[lane]};
        }
      }
    }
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
  }
  DriftRecordsResult result{eventCount, escaped != 0 ? 1 : 0, _mm512_reduce_max_pd(maxW2)};
  const DriftRecordsResult tail =
      driftRecordsScalar<kPendingKick>(records, force, p, i, end, events + eventCount);
  result.events += tail.events;
  result.escaped |= tail.escaped;
  result.maxPeculiar2 = std::max(result.maxPeculiar2, tail.maxPeculiar2);
  return result;
}

DriftRecordsResult driftRecordsAvx512Path(bool pendingKick, double* records, const double* force,
                                          const DriftParams& p, std::size_t begin,
                                          std::size_t end, DriftEvent* events) {
  return pendingKick ? driftRecordsAvx512<true>(records, force, p, begin, end, events)
                     : driftRecordsAvx512<false>(records, force, p, begin, end, events);
}

std::size_t keepListCandidatesAvx512(const ListSearch& s, const ListCandidates& c,
                                     const ListRange* ranges, std::size_t rangeCount,
                                     std::int32_t* __restrict out) {
  const MinimumImageSimd image(s.box);
  const __m512d vxi = _mm512_set1_pd(s.xi), vyi = _mm512_set1_pd(s.yi);
  const __m512d vdi = _mm512_set1_pd(s.di);
  const __m512d vcut = _mm512_set1_pd(s.cutoffFactor), vskin = _mm512_set1_pd(s.skin);
  const __m512d halfOne = _mm512_set1_pd(0.5);
  const __m256i self = _mm256_set1_epi32(s.self);
  std::size_t found = 0;
  for (std::size_t r = 0; r < rangeCount; ++r) {
    const int end = ranges[r].end;
    for (int k = ranges[r].begin; k < end; k += 8) {
      const auto lanes = static_cast<unsigned>(std::min(8, end - k));
      const auto active = static_cast<__mmask8>((1u << lanes) - 1u);
      const __m256i j = _mm256_maskz_loadu_epi32(active, c.index + k);
      __m512d dx = _mm512_sub_pd(vxi, _mm512_maskz_loadu_pd(active, c.x + k));
      __m512d dy = _mm512_sub_pd(vyi, _mm512_maskz_loadu_pd(active, c.y + k));
      image.apply(dx, dy);
      const __m512d dj = _mm512_maskz_loadu_pd(active, c.d + k);
      const __m512d dij = _mm512_mul_pd(halfOne, _mm512_add_pd(vdi, dj));
      const __m512d rl = _mm512_add_pd(_mm512_mul_pd(dij, vcut), vskin);
      const __m512d r2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
      const __mmask8 near = _mm512_cmp_pd_mask(r2, _mm512_mul_pd(rl, rl), _CMP_LT_OQ);
      const __mmask8 keep = near & _mm256_mask_cmpgt_epi32_mask(active, j, self);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + found),
                          _mm256_maskz_compress_epi32(keep, j));
      found += static_cast<std::size_t>(__builtin_popcount(keep));
    }
  }
  return found;
}

}  // namespace

const SimdKernels& avx512Kernels() {
  static const SimdKernels kernels{SimdPath::kAvx512, repulsivePairsAvx512, attractivePairsAvx512,
                                   driftRecordsAvx512Path, keepListCandidatesAvx512};
  return kernels;
}

}  // namespace rheoband::particle
