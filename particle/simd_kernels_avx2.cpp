// The AVX2 path of simd_kernels.hpp (built with -mavx2; run only where cpuid reports AVX2), four
// pairs or particles per vector. Same operations in the same order as the scalar path, so the
// same bits. AVX2 has no compress store and slow gathers on several cores (Zen 2/3 among them):
// a pair's two records are read with one 32-byte load each, subtracted, and the four differences
// transposed in registers; the near pairs are packed with a permutation from a 16-entry table
// indexed by the lane mask.
#include <immintrin.h>

#include <algorithm>
#include <array>
#include <cstring>

#include "particle/drift.hpp"
#include "particle/potential.hpp"
#include "particle/simd_kernels.hpp"

namespace rheoband::particle {

namespace {

// Lane permutations that move the lanes set in a 4-bit mask to the front: in decreasing lane
// order for the near pairs (the list is walked backwards), for four doubles (eight 32-bit halves)
// and four 32-bit integers; in increasing order for the list build's candidates.
struct CompressTables {
  alignas(32) std::int32_t doublesReversed[16][8];
  alignas(32) std::int32_t intsReversed[16][8];
  alignas(32) std::int32_t ints[16][8];
};
constexpr CompressTables makeCompressTables() {
  CompressTables t{};
  for (int mask = 0; mask < 16; ++mask) {
    int k = 0, kr = 0;
    for (int lane = 0; lane < 4; ++lane) {
      if ((mask >> lane) & 1) t.ints[mask][k++] = lane;
      const int down = 3 - lane;
      if ((mask >> down) & 1) {
        t.doublesReversed[mask][2 * kr] = 2 * down;
        t.doublesReversed[mask][2 * kr + 1] = 2 * down + 1;
        t.intsReversed[mask][kr++] = down;
      }
    }
  }
  return t;
}
constexpr CompressTables kCompress = makeCompressTables();

inline __m256d compress(__m256d v, __m256i perm) {
  return _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(v), perm));
}

// LeesEdwardsBox::minimumImage on four lanes: the same operations in the same order.
struct MinimumImage4 {
  __m256d length, half, minusHalf, offset, one;
  explicit MinimumImage4(const LeesEdwardsBox& box)
      : length(_mm256_set1_pd(box.length())),
        half(_mm256_set1_pd(0.5 * box.length())),
        minusHalf(_mm256_set1_pd(-(0.5 * box.length()))),
        offset(_mm256_set1_pd(box.wrappedOffset())),
        one(_mm256_set1_pd(1.0)) {}
  __m256d apply(__m256d& dx, __m256d& dy) const {
    const __m256d shiftY =
        _mm256_sub_pd(_mm256_and_pd(_mm256_cmp_pd(dy, half, _CMP_GT_OQ), one),
                      _mm256_and_pd(_mm256_cmp_pd(dy, minusHalf, _CMP_LT_OQ), one));
    dy = _mm256_sub_pd(dy, _mm256_mul_pd(shiftY, length));
    dx = _mm256_sub_pd(dx, _mm256_mul_pd(shiftY, offset));
    const __m256d shiftX =
        _mm256_sub_pd(_mm256_and_pd(_mm256_cmp_pd(dx, half, _CMP_GT_OQ), one),
                      _mm256_and_pd(_mm256_cmp_pd(dx, minusHalf, _CMP_LT_OQ), one));
    dx = _mm256_sub_pd(dx, _mm256_mul_pd(shiftX, length));
    return shiftY;
  }
};

// (x_i - x_j, y_i - y_j, vx_i - vx_j, vy_i - vy_j) of pairs (i[l], j[l]), l = 0..3, as four
// vectors of the lanes l: the records' differences first (one subtraction per pair), then one
// transpose in registers. The same subtractions as element by element.
inline void recordDifferences(const double* rec, const std::int32_t* i, const std::int32_t* j,
                              __m256d& dx, __m256d& dy, __m256d& dvx, __m256d& dvy) {
  auto difference = [&](int l) {
    return _mm256_sub_pd(_mm256_load_pd(rec + 4 * static_cast<std::ptrdiff_t>(i[l])),
                         _mm256_load_pd(rec + 4 * static_cast<std::ptrdiff_t>(j[l])));
  };
  const __m256d d0 = difference(0), d1 = difference(1), d2 = difference(2), d3 = difference(3);
  const __m256d t0 = _mm256_unpacklo_pd(d0, d1);  // dx0 dx1 dvx0 dvx1
  const __m256d t1 = _mm256_unpackhi_pd(d0, d1);  // dy0 dy1 dvy0 dvy1
  const __m256d t2 = _mm256_unpacklo_pd(d2, d3);  // dx2 dx3 dvx2 dvx3
  const __m256d t3 = _mm256_unpackhi_pd(d2, d3);
  dx = _mm256_permute2f128_pd(t0, t2, 0x20);
  dvx = _mm256_permute2f128_pd(t0, t2, 0x31);
  dy = _mm256_permute2f128_pd(t1, t3, 0x20);
  dvy = _mm256_permute2f128_pd(t1, t3, 0x31);
}

std::size_t selectNearPairsAvx2(const NearPairInput& in, std::size_t begin, std::size_t end,
                                const NearPairs& out) {
  if (end <= begin) return 0;
  const MinimumImage4 image(in.box);
  const __m256d cut = _mm256_set1_pd(in.cutoffFactor);
  const __m256d jump = _mm256_set1_pd(in.jump);
  const std::uint8_t* codes = in.pairCode;
  const __m256 codeDiameter =
      codes != nullptr ? _mm256_castpd_ps(_mm256_loadu_pd(in.codeDiameter)) : _mm256_setzero_ps();
  // (local copies: the stores through them cannot alias the struct, so they are not reloaded)
  double* __restrict nearDx = out.dx;
  double* __restrict nearDy = out.dy;
  double* __restrict nearDvx = out.dvx;
  double* __restrict nearDvy = out.dvy;
  double* __restrict nearD = out.d;
  std::int32_t* __restrict nearFirst = out.first;
  std::int32_t* __restrict nearSecond = out.second;
  const double* records = in.records;
  const std::int32_t* first = in.first;
  const std::int32_t* second = in.second;
  const double* pairDiameter = in.pairDiameter;
  const std::size_t pairCount = in.pairCount;
  std::size_t count = 0;
  // the vectors start at begin + 4 k, as in a forward walk, and are walked backwards (the last
  // one may be partial); the near pairs leave each vector in decreasing lane order
  for (std::size_t p = begin + (end - 1 - begin) / 4 * 4;; p -= 4) {
    const auto lanes = static_cast<unsigned>(std::min<std::size_t>(4, end - p));
    const unsigned active = (1u << lanes) - 1u;
    const std::int32_t* ii = first + p;
    const std::int32_t* jj = second + p;
    alignas(16) std::int32_t iiLast[4], jjLast[4];
    alignas(32) double dLast[4];
    const double* dd = pairDiameter + p;
    if (p + 4 > pairCount) {  // the list's last vector: spare lanes repeat its last pair
      for (unsigned l = 0; l < 4; ++l) {
        const unsigned q = std::min(l, lanes - 1);
        iiLast[l] = ii[q];
        jjLast[l] = jj[q];
        dLast[l] = dd[q];
      }
      ii = iiLast;
      jj = jjLast;
      dd = dLast;
    }
    __m256d dx, dy, dvxPlain, dvy;
    recordDifferences(records, ii, jj, dx, dy, dvxPlain, dvy);
    __m256d dij;
    if (codes != nullptr) {  // d_ij from the pair's one-byte code (8 spare codes: no overread)
      std::int32_t four;
      std::memcpy(&four, codes + p, sizeof four);
      const __m256i code = _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(four));
      const __m256i low = _mm256_slli_epi64(code, 1);  // halves 2 c and 2 c + 1 of entry c
      const __m256i halves = _mm256_or_si256(
          low, _mm256_slli_epi64(_mm256_add_epi64(low, _mm256_set1_epi64x(1)), 32));
      dij = _mm256_castps_pd(_mm256_permutevar8x32_ps(codeDiameter, halves));
    } else {
      dij = _mm256_loadu_pd(dd);
    }
    const __m256d shiftY = image.apply(dx, dy);
    const __m256d r2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
    const __m256d rc = _mm256_mul_pd(cut, dij);
    const unsigned inside = static_cast<unsigned>(_mm256_movemask_pd(
                                _mm256_cmp_pd(r2, _mm256_mul_pd(rc, rc), _CMP_LT_OQ))) &
                            active;
    // stored whatever the mask (no branch: about a fifth of the vectors hold no near pair, at
    // random, and the mispredictions cost more than the stores)
    const __m256d dvx = _mm256_sub_pd(dvxPlain, _mm256_mul_pd(shiftY, jump));
    const __m256i perm =
        _mm256_load_si256(reinterpret_cast<const __m256i*>(kCompress.doublesReversed[inside]));
    _mm256_storeu_pd(nearDx + count, compress(dx, perm));
    _mm256_storeu_pd(nearDy + count, compress(dy, perm));
    _mm256_storeu_pd(nearDvx + count, compress(dvx, perm));
    _mm256_storeu_pd(nearDvy + count, compress(dvy, perm));
    _mm256_storeu_pd(nearD + count, compress(dij, perm));
    const __m256i intPerm =
        _mm256_load_si256(reinterpret_cast<const __m256i*>(kCompress.intsReversed[inside]));
    auto packIndices = [&](const std::int32_t* from, std::int32_t* to) {
      const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(from));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(to + count),
                       _mm256_castsi256_si128(
                           _mm256_permutevar8x32_epi32(_mm256_castsi128_si256(v), intPerm)));
    };
    packIndices(ii, nearFirst);
    packIndices(jj, nearSecond);
    count += static_cast<std::size_t>(__builtin_popcount(inside));
    if (p == begin) break;
  }
  return count;
}

inline __m256d forceSimd(const HarmonicRepulsion&, __m256d x, __m256d invD) {
  return _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(2.0), _mm256_sub_pd(_mm256_set1_pd(1.0), x)),
                       invD);
}
inline __m256d forceSimd(const SoftAttraction& pot, __m256d x, __m256d invD) {
  const __m256d repulsive = _mm256_mul_pd(
      _mm256_mul_pd(_mm256_set1_pd(2.0), _mm256_sub_pd(_mm256_set1_pd(1.0), x)), invD);
  const __m256d attractive = _mm256_mul_pd(
      _mm256_mul_pd(_mm256_set1_pd(-2.0), _mm256_sub_pd(_mm256_set1_pd(1.0 + 2.0 * pot.u), x)),
      invD);
  const __m256d near = _mm256_cmp_pd(x, _mm256_set1_pd(1.0 + pot.u), _CMP_LT_OQ);
  return _mm256_blendv_pd(attractive, repulsive, near);
}

template <class Potential>
double nearPairForcesAvx2(const Potential& pot, double damping, std::size_t count,
                          const NearPairs& near, double* __restrict bf) {
  // pad the last vector with a unit separation and diameter (x = 1: no change to the minimum,
  // no division by zero); its forces land in the spare slots
  for (std::size_t c = count; c < (count + 3) / 4 * 4; ++c) {
    near.dx[c] = 1.0;
    near.dy[c] = 0.0;
    near.dvx[c] = 0.0;
    near.dvy[c] = 0.0;
    near.d[c] = 1.0;
  }
  const __m256d one = _mm256_set1_pd(1.0);
  const __m256d b = _mm256_set1_pd(damping);
  __m256d minX = one;
  for (std::size_t c = 0; c < count; c += 4) {
    const __m256d dx = _mm256_loadu_pd(near.dx + c);
    const __m256d dy = _mm256_loadu_pd(near.dy + c);
    const __m256d dvx = _mm256_loadu_pd(near.dvx + c);
    const __m256d dvy = _mm256_loadu_pd(near.dvy + c);
    const __m256d dij = _mm256_loadu_pd(near.d + c);
    const __m256d r2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
    const __m256d r = _mm256_sqrt_pd(r2);
    const __m256d invRD = _mm256_div_pd(one, _mm256_mul_pd(r, dij));
    const __m256d invR = _mm256_mul_pd(invRD, dij);
    const __m256d invD = _mm256_mul_pd(invRD, r);
    const __m256d x = _mm256_mul_pd(r, invD);
    const __m256d overlap = _mm256_cmp_pd(x, one, _CMP_LT_OQ);
    const __m256d dampingForce = _mm256_and_pd(
        overlap,
        _mm256_mul_pd(
            _mm256_mul_pd(b, _mm256_add_pd(_mm256_mul_pd(dvx, dx), _mm256_mul_pd(dvy, dy))), invR));
    const __m256d fOverR =
        _mm256_mul_pd(_mm256_sub_pd(forceSimd(pot, x, invD), dampingForce), invR);
    minX = _mm256_blendv_pd(minX, x, _mm256_cmp_pd(x, minX, _CMP_LT_OQ));  // std::min(minX, x)
    const __m256d fx = _mm256_mul_pd(fOverR, dx), fy = _mm256_mul_pd(fOverR, dy);
    const __m256d lo = _mm256_unpacklo_pd(fx, fy);  // fx0 fy0 fx2 fy2
    const __m256d hi = _mm256_unpackhi_pd(fx, fy);  // fx1 fy1 fx3 fy3
    _mm256_storeu_pd(bf + 2 * c, _mm256_permute2f128_pd(lo, hi, 0x20));
    _mm256_storeu_pd(bf + 2 * c + 4, _mm256_permute2f128_pd(lo, hi, 0x31));
  }
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, minX);
  return std::min(std::min(lanes[0], lanes[1]), std::min(lanes[2], lanes[3]));
}

// Two passes: the near pairs selected and packed (their separations, relative velocities and
// d_ij), then their forces on full vectors. One pass that computes every listed pair's force
// and packs only the forces executes as many instructions (more square roots and divisions,
// fewer permutations and stores) and was no faster.
template <class Potential>
std::size_t pairForcesAvx2(const Potential& pot, double damping, const NearPairInput& in,
                           std::size_t begin, std::size_t end, const NearPairs& scratch,
                           double* force, double& minX) {
  const std::size_t near = selectNearPairsAvx2(in, begin, end, scratch);
  minX = std::min(minX, nearPairForcesAvx2(pot, damping, near, scratch, force));
  return near;
}

std::size_t repulsivePairsAvx2(double damping, const NearPairInput& in, std::size_t begin,
                               std::size_t end, const NearPairs& scratch, double* force,
                               double& minX) {
  return pairForcesAvx2(HarmonicRepulsion{}, damping, in, begin, end, scratch, force, minX);
}
std::size_t attractivePairsAvx2(double u, double damping, const NearPairInput& in,
                                std::size_t begin, std::size_t end, const NearPairs& scratch,
                                double* force, double& minX) {
  return pairForcesAvx2(SoftAttraction{u}, damping, in, begin, end, scratch, force, minX);
}

// Four records (x, y, vx, vy) per step of the loop, transposed to x, y, vx, vy vectors and back.
template <bool kPendingKick>
DriftRecordsResult driftRecordsAvx2(double* __restrict records, const double* __restrict force,
                                    const DriftParams& p, std::size_t begin, std::size_t end,
                                    DriftEvent* __restrict events) {
  const __m256d dt = _mm256_set1_pd(p.dt), half = _mm256_set1_pd(p.half);
  const __m256d length = _mm256_set1_pd(p.length), offset = _mm256_set1_pd(p.offset);
  const __m256d jump = _mm256_set1_pd(p.jump), rate = _mm256_set1_pd(p.rate);
  const __m256d halfLength = _mm256_set1_pd(0.5 * p.length);
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  auto oneWhere = [&](__m256d m) { return _mm256_and_pd(m, one); };
  __m256d escaped = zero;  // all-ones lanes where a particle left the cell
  __m256d maxW2 = zero;
  std::size_t eventCount = 0;
  std::size_t i = begin;
  for (; i + 4 <= end; i += 4) {
    double* rec = records + 4 * i;
    const __m256d r0 = _mm256_loadu_pd(rec), r1 = _mm256_loadu_pd(rec + 4);
    const __m256d r2 = _mm256_loadu_pd(rec + 8), r3 = _mm256_loadu_pd(rec + 12);
    const __m256d t0 = _mm256_unpacklo_pd(r0, r1), t1 = _mm256_unpackhi_pd(r0, r1);
    const __m256d t2 = _mm256_unpacklo_pd(r2, r3), t3 = _mm256_unpackhi_pd(r2, r3);
    const __m256d xr = _mm256_permute2f128_pd(t0, t2, 0x20);
    const __m256d yr = _mm256_permute2f128_pd(t1, t3, 0x20);
    __m256d vx = _mm256_permute2f128_pd(t0, t2, 0x31);
    __m256d vy = _mm256_permute2f128_pd(t1, t3, 0x31);
    const __m256d f0 = _mm256_loadu_pd(force + 2 * i), f1 = _mm256_loadu_pd(force + 2 * i + 4);
    // f0 = fx0 fy0 fx1 fy1, f1 = fx2 fy2 fx3 fy3
    const __m256d fa = _mm256_permute2f128_pd(f0, f1, 0x20);  // fx0 fy0 fx2 fy2
    const __m256d fb = _mm256_permute2f128_pd(f0, f1, 0x31);  // fx1 fy1 fx3 fy3
    const __m256d fx = _mm256_unpacklo_pd(fa, fb);  // fx0 fx1 fx2 fx3
    const __m256d fy = _mm256_unpackhi_pd(fa, fb);
    if constexpr (kPendingKick) {
      vx = _mm256_add_pd(vx, _mm256_mul_pd(half, fx));
      vy = _mm256_add_pd(vy, _mm256_mul_pd(half, fy));
    }
    const __m256d vxHalf = _mm256_add_pd(vx, _mm256_mul_pd(half, fx));
    const __m256d vyHalf = _mm256_add_pd(vy, _mm256_mul_pd(half, fy));
    const __m256d wx = _mm256_sub_pd(vxHalf, _mm256_mul_pd(rate, _mm256_sub_pd(yr, halfLength)));
    maxW2 = _mm256_max_pd(_mm256_add_pd(_mm256_mul_pd(wx, wx), _mm256_mul_pd(vyHalf, vyHalf)),
                          maxW2);
    __m256d x = _mm256_add_pd(xr, _mm256_mul_pd(dt, vxHalf));
    __m256d y = _mm256_add_pd(yr, _mm256_mul_pd(dt, vyHalf));
    const __m256d x0 = x;
    const __m256d crossed = _mm256_sub_pd(oneWhere(_mm256_cmp_pd(y, length, _CMP_GE_OQ)),
                                          oneWhere(_mm256_cmp_pd(y, zero, _CMP_LT_OQ)));
    y = _mm256_sub_pd(y, _mm256_mul_pd(crossed, length));
    x = _mm256_sub_pd(x, _mm256_mul_pd(crossed, offset));
    const __m256d wrapX = _mm256_sub_pd(oneWhere(_mm256_cmp_pd(x, length, _CMP_GE_OQ)),
                                        oneWhere(_mm256_cmp_pd(x, zero, _CMP_LT_OQ)));
    x = _mm256_sub_pd(x, _mm256_mul_pd(wrapX, length));
    x = _mm256_sub_pd(x, _mm256_mul_pd(oneWhere(_mm256_cmp_pd(x, length, _CMP_GE_OQ)), length));
    const __m256d inside = _mm256_and_pd(
        _mm256_and_pd(_mm256_cmp_pd(y, zero, _CMP_GE_OQ), _mm256_cmp_pd(y, length, _CMP_LT_OQ)),
        _mm256_and_pd(_mm256_cmp_pd(x, zero, _CMP_GE_OQ), _mm256_cmp_pd(x, length, _CMP_LT_OQ)));
    escaped = _mm256_or_pd(escaped, _mm256_xor_pd(inside, _mm256_castsi256_pd(
                                                              _mm256_set1_epi64x(-1))));
    // rare: a crossing or a wrap (or a NaN, which is also an escape)
    const int event = _mm256_movemask_pd(_mm256_or_pd(_mm256_cmp_pd(crossed, zero, _CMP_NEQ_OQ),
                                                      _mm256_cmp_pd(x0, x, _CMP_NEQ_UQ)));
    if (event != 0) {
      alignas(32) double moved[4], crossings[4];
      _mm256_store_pd(moved, _mm256_sub_pd(x0, x));
      _mm256_store_pd(crossings, crossed);
      for (int lane = 0; lane < 4; ++lane) {
        if ((event >> lane) & 1) {
          events[eventCount++] = {static_cast<std::int32_t>(i + static_cast<std::size_t>(lane)),
                                  moved[lane], crossings[lane]};
        }
      }
    }
    const __m256d vxOut = _mm256_sub_pd(vxHalf, _mm256_mul_pd(crossed, jump));
    // back to records: the transpose is its own inverse
    const __m256d u0 = _mm256_unpacklo_pd(x, y), u1 = _mm256_unpackhi_pd(x, y);  // x0 y0 x2 y2
    const __m256d u2 = _mm256_unpacklo_pd(vxOut, vyHalf), u3 = _mm256_unpackhi_pd(vxOut, vyHalf);
    _mm256_storeu_pd(rec, _mm256_permute2f128_pd(u0, u2, 0x20));
    _mm256_storeu_pd(rec + 4, _mm256_permute2f128_pd(u1, u3, 0x20));
    _mm256_storeu_pd(rec + 8, _mm256_permute2f128_pd(u0, u2, 0x31));
    _mm256_storeu_pd(rec + 12, _mm256_permute2f128_pd(u1, u3, 0x31));
  }
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, maxW2);
  DriftRecordsResult result{eventCount, _mm256_movemask_pd(escaped) != 0 ? 1 : 0,
                            std::max(std::max(lanes[0], lanes[1]), std::max(lanes[2], lanes[3]))};
  const DriftRecordsResult tail =
      driftRecordsScalar<kPendingKick>(records, force, p, i, end, events + eventCount);
  result.events += tail.events;
  result.escaped |= tail.escaped;
  result.maxPeculiar2 = std::max(result.maxPeculiar2, tail.maxPeculiar2);
  return result;
}

DriftRecordsResult driftRecordsAvx2Path(bool pendingKick, double* records, const double* force,
                                        const DriftParams& p, std::size_t begin, std::size_t end,
                                        DriftEvent* events) {
  return pendingKick ? driftRecordsAvx2<true>(records, force, p, begin, end, events)
                     : driftRecordsAvx2<false>(records, force, p, begin, end, events);
}

std::size_t keepListCandidatesAvx2(const ListSearch& s, const ListCandidates& c,
                                   const ListRange* ranges, std::size_t rangeCount,
                                   std::int32_t* __restrict out) {
  const MinimumImage4 image(s.box);
  const __m256d xi = _mm256_set1_pd(s.xi), yi = _mm256_set1_pd(s.yi), di = _mm256_set1_pd(s.di);
  const __m256d cut = _mm256_set1_pd(s.cutoffFactor), skin = _mm256_set1_pd(s.skin);
  const __m256d halfOne = _mm256_set1_pd(0.5);
  const __m128i self = _mm_set1_epi32(s.self);
  const __m128i laneIndex = _mm_set_epi32(3, 2, 1, 0);
  std::size_t found = 0;
  for (std::size_t r = 0; r < rangeCount; ++r) {
    const int end = ranges[r].end;
    for (int k = ranges[r].begin; k < end; k += 4) {
      // the last vector may be partial: masked loads (no read past the arrays), masked keep
      const __m128i active32 = _mm_cmplt_epi32(laneIndex, _mm_set1_epi32(end - k));
      const __m256i active64 = _mm256_cvtepi32_epi64(active32);
      const __m128i j = _mm_maskload_epi32(c.index + k, active32);
      __m256d dx = _mm256_sub_pd(xi, _mm256_maskload_pd(c.x + k, active64));
      __m256d dy = _mm256_sub_pd(yi, _mm256_maskload_pd(c.y + k, active64));
      image.apply(dx, dy);
      const __m256d dij =
          _mm256_mul_pd(halfOne, _mm256_add_pd(di, _mm256_maskload_pd(c.d + k, active64)));
      const __m256d rl = _mm256_add_pd(_mm256_mul_pd(dij, cut), skin);
      const __m256d r2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
      const int near = _mm256_movemask_pd(_mm256_cmp_pd(r2, _mm256_mul_pd(rl, rl), _CMP_LT_OQ));
      const int higher =
          _mm_movemask_ps(_mm_castsi128_ps(_mm_and_si128(_mm_cmpgt_epi32(j, self), active32)));
      const int keep = near & higher;
      const __m256i perm =
          _mm256_load_si256(reinterpret_cast<const __m256i*>(kCompress.ints[keep]));
      _mm_storeu_si128(reinterpret_cast<__m128i*>(out + found),
                       _mm256_castsi256_si128(
                           _mm256_permutevar8x32_epi32(_mm256_castsi128_si256(j), perm)));
      found += static_cast<std::size_t>(__builtin_popcount(static_cast<unsigned>(keep)));
    }
  }
  return found;
}

}  // namespace

const SimdKernels& avx2Kernels() {
  static const SimdKernels kernels{SimdPath::kAvx2, repulsivePairsAvx2, attractivePairsAvx2,
                                   driftRecordsAvx2Path, keepListCandidatesAvx2};
  return kernels;
}

}  // namespace rheoband::particle
