#pragma once
// The drift of velocity Verlet on the packed records: first half kick, drift, Lees-Edwards remap,
// and the unwrapped coordinates. driftReference is the reference: it updates every particle's
// unwrapped coordinates in the loop. The fast path reads and writes only the records and the
// forces (the drift is bandwidth-bound: 80 of the reference's 128 bytes per particle):
// - driftRecords (driftRecordsSimd on AVX-512, eight records at a time with whole-vector loads
//   and stores) moves the records and lists the particles whose step crossed the y boundary or
//   wrapped in x (DriftEvent, rare);
// - driftUnwrapped then updates the unwrapped coordinates of those particles and of the particles
//   some images away from the cell (imageBits: they stream by a velocity jump per image each
//   step), with the reference's arithmetic. The others' unwrapped coordinates do not change.
// Both report the largest squared peculiar velocity, (vx - rate (y - L/2), vy) at the half step,
// which bounds the growth of the rebuild rule's D (Simulation::listNeedsRebuild).
// tests/particle/test_pair_kernel_simd.cpp compares the fast paths with the reference bit for bit.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "particle/simd.hpp"

namespace rheoband::particle {

struct DriftArrays {
  double* records;      // (x, y, vx, vy) per particle
  const double* force;  // (fx, fy) per particle
  double *unwrapX, *unwrapY;
};
struct DriftParams {
  double dt, half, length, offset, jump, invLength, jumpDt;
  double rate;  // of the imposed shear, for the peculiar velocity
};
// A particle whose step crossed the y boundary (crossed = +1 through the top, -1 through the
// bottom) or wrapped in x: its unwrapped x takes moved = x before the remap - x after.
struct DriftEvent {
  std::int32_t index;
  double moved, crossed;
};
// One thread's part of a drift, a cache line apart from the next thread's.
struct alignas(64) DriftOutput {
  int escaped = 0;             // a particle left the cell (or became NaN): a blow-up
  double maxPeculiar2 = 0.0;   // the largest squared peculiar velocity
  std::vector<DriftEvent> events;  // in increasing index
  void clear() {
    escaped = 0;
    maxPeculiar2 = 0.0;
    events.clear();
  }
};

// One particle's step: with kPendingKick the deferred closing kick of the last step first (the
// same operations as applying it then), the half kick, the drift and the Lees-Edwards remap.
struct ParticleDrift {
  double vx, vy;       // at the half step, after the remap (the velocity jump across y)
  double x, y;         // after the remap
  double moved;        // x before the remap - x after
  double crossed;      // +1 through the top, -1 through the bottom, else 0
  double peculiar2;    // |(vx - rate (y - L/2), vy)|^2 at the half step, y before the step
  int escaped;         // left the cell anyway (or became NaN): a blow-up, reported by the caller
};
template <bool kPendingKick>
inline ParticleDrift driftParticle(const double* records, const double* force,
                                   const DriftParams& p, std::size_t i) {
  const double fx = force[2 * i], fy = force[2 * i + 1];
  double vx = records[4 * i + 2], vy = records[4 * i + 3];
  if constexpr (kPendingKick) {
    vx += p.half * fx;
    vy += p.half * fy;
  }
  const double vxHalf = vx + p.half * fx;
  const double vyHalf = vy + p.half * fy;
  const double yOld = records[4 * i + 1];
  const double wx = vxHalf - p.rate * (yOld - 0.5 * p.length);
  const double length = p.length;
  double x = records[4 * i] + p.dt * vxHalf;
  double y = yOld + p.dt * vyHalf;
  const double x0 = x;
  // Leaving through the top, the particle re-enters as the image below, shifted back by the
  // offset and slower by the velocity jump (LAMMPS "remap v").
  const double crossed = (y >= length ? 1.0 : 0.0) - (y < 0.0 ? 1.0 : 0.0);
  y -= crossed * length;
  x -= crossed * p.offset;
  // after the remap x lies in [-L/2, 3L/2) unless the particle flew half a box in one step
  x -= ((x >= length ? 1.0 : 0.0) - (x < 0.0 ? 1.0 : 0.0)) * length;
  x -= (x >= length ? 1.0 : 0.0) * length;  // -tiny + L rounds to L
  const int escaped = static_cast<int>(!((y >= 0.0) & (y < length) & (x >= 0.0) & (x < length)));
  return {vxHalf - crossed * p.jump, vyHalf, x, y, x0 - x, crossed,
          wx * wx + vyHalf * vyHalf, escaped};
}

inline void storeRecord(double* records, std::size_t i, const ParticleDrift& d) {
  records[4 * i] = d.x;
  records[4 * i + 1] = d.y;
  records[4 * i + 2] = d.vx;
  records[4 * i + 3] = d.vy;
}

// Particles [begin, end), every particle's unwrapped coordinates updated in the loop. In the
// sheared plane a particle streams faster than its image in the cell by a velocity jump per net
// crossing of y so far (images).
// (the loops take the arrays as restrict parameters: they never overlap)
template <bool kPendingKick>
void driftReference(double* __restrict records, const double* __restrict force,
                    double* __restrict ux, double* __restrict uy, const DriftParams& p,
                    std::size_t begin, std::size_t end, int& escapedOut, double& maxPeculiar2Out) {
  int escaped = 0;
  double maxW2 = 0.0;
#pragma omp simd reduction(| : escaped) reduction(max : maxW2)
  for (std::size_t i = begin; i < end; ++i) {
    const ParticleDrift d = driftParticle<kPendingKick>(records, force, p, i);
    maxW2 = std::max(maxW2, d.peculiar2);
    escaped |= d.escaped;
    const double images = std::nearbyint(uy[i] * p.invLength);
    uy[i] += d.crossed * p.length;
    ux[i] += d.moved + images * p.jumpDt;
    storeRecord(records, i, d);
  }
  escapedOut |= escaped;
  maxPeculiar2Out = std::max(maxPeculiar2Out, maxW2);
}

// The records of [begin, end) as driftReference moves them; the unwrapped coordinates are left
// to driftUnwrapped, with the events listed in out.
template <bool kPendingKick>
void driftRecords(double* __restrict records, const double* __restrict force,
                  const DriftParams& p, std::size_t begin, std::size_t end, DriftOutput& out) {
  for (std::size_t i = begin; i < end; ++i) {
    const ParticleDrift d = driftParticle<kPendingKick>(records, force, p, i);
    out.maxPeculiar2 = std::max(out.maxPeculiar2, d.peculiar2);
    out.escaped |= d.escaped;
    if (d.crossed != 0.0 || !(d.moved == 0.0)) {
      out.events.push_back({static_cast<std::int32_t>(i), d.moved, d.crossed});
    }
    storeRecord(records, i, d);
  }
}

// Whether a particle is some images away from the cell: bit i of imageBits.
inline bool awayFromCell(double unwrapY, double invLength) {
  return std::nearbyint(unwrapY * invLength) != 0.0;
}

// The unwrapped coordinates of [begin, end) after driftRecords: what driftReference adds, to
// the particles that can get anything but +0 (an event, or some images away from the cell).
inline void driftUnwrapped(double* __restrict ux, double* __restrict uy,
                           const std::uint64_t* __restrict imageBits, const DriftParams& p,
                           std::size_t begin, std::size_t end,
                           const std::vector<DriftEvent>& events) {
  const double invLength = p.invLength, jumpDt = p.jumpDt, length = p.length;
  std::size_t next = 0;  // the first event not below the particle at hand
  for (std::size_t word = begin / 64; word * 64 < end; ++word) {
    std::uint64_t bits = imageBits[word];
    if (word * 64 < begin) bits &= ~std::uint64_t{0} << (begin - word * 64);
    if ((word + 1) * 64 > end) bits &= (std::uint64_t{1} << (end - word * 64)) - 1;
    while (bits != 0) {
      const std::size_t i = word * 64 + static_cast<std::size_t>(__builtin_ctzll(bits));
      bits &= bits - 1;
      while (next < events.size() && static_cast<std::size_t>(events[next].index) < i) ++next;
      if (next < events.size() && static_cast<std::size_t>(events[next].index) == i) continue;
      ux[i] += 0.0 + std::nearbyint(uy[i] * invLength) * jumpDt;  // moved is +0
    }
  }
  for (const DriftEvent& e : events) {
    const auto i = static_cast<std::size_t>(e.index);
    const double images = std::nearbyint(uy[i] * invLength);
    uy[i] += e.crossed * length;
    ux[i] += e.moved + images * jumpDt;
  }
}

#if defined(__AVX512F__)
template <bool kPendingKick>
void driftRecordsSimd(double* __restrict records, const double* __restrict force,
                      const DriftParams& p, std::size_t begin, std::size_t end, DriftOutput& out) {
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
          out.events.push_back({static_cast<std::int32_t>(i + lane), moved[lane], crossings[lane]});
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
  out.escaped |= static_cast<int>(escaped != 0);
  out.maxPeculiar2 = std::max(out.maxPeculiar2, _mm512_reduce_max_pd(maxW2));
  driftRecords<kPendingKick>(records, force, p, i, end, out);
}
#endif

// The fast drift of [begin, end): the records (vectorized where the compiler targets AVX-512),
// then the unwrapped coordinates.
template <bool kPendingKick>
void driftRange(const DriftArrays& a, const std::uint64_t* imageBits, const DriftParams& p,
                std::size_t begin, std::size_t end, DriftOutput& out) {
#if defined(__AVX512F__)
  driftRecordsSimd<kPendingKick>(a.records, a.force, p, begin, end, out);
#else
  driftRecords<kPendingKick>(a.records, a.force, p, begin, end, out);
#endif
  driftUnwrapped(a.unwrapX, a.unwrapY, imageBits, p, begin, end, out.events);
}
inline void driftRange(bool pendingKick, const DriftArrays& a, const std::uint64_t* imageBits,
                       const DriftParams& p, std::size_t begin, std::size_t end,
                       DriftOutput& out) {
  if (pendingKick) {
    driftRange<true>(a, imageBits, p, begin, end, out);
  } else {
    driftRange<false>(a, imageBits, p, begin, end, out);
  }
}

}  // namespace rheoband::particle
