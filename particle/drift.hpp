#pragma once
// The drift of velocity Verlet on the packed records: first half kick, drift, Lees-Edwards remap,
// and the unwrapped coordinates. driftReference is the reference: it updates every particle's
// unwrapped coordinates in the loop. The fast path reads and writes only the records and the
// forces (the drift is bandwidth-bound: 80 of the reference's 128 bytes per particle):
// - driftRecords (a kernel of the SIMD path, simd_kernels.hpp: driftRecordsScalar below, or a
//   vector kernel with whole-vector loads and stores) moves the records and lists the particles
//   whose step crossed the y boundary or wrapped in x (DriftEvent, rare);
// - driftUnwrapped then updates the unwrapped coordinates of those particles and of the particles
//   some images away from the cell (imageBits: they stream by a velocity jump per image each
//   step), with the reference's arithmetic. The others' unwrapped coordinates do not change.
// Both report the largest squared peculiar velocity, (vx - rate (y - L/2), vy) at the half step,
// which bounds the growth of the rebuild rule's D (Simulation::listNeedsRebuild).
// tests/particle/test_simd_paths.cpp compares every path with the reference bit for bit.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "particle/simd_kernels.hpp"

namespace rheoband::particle {

struct DriftArrays {
  double* records;      // (x, y, vx, vy) per particle
  const double* force;  // (fx, fy) per particle
  double *unwrapX, *unwrapY;
};
// DriftEvent (simd_kernels.hpp): a particle whose step crossed the y boundary (crossed = +1
// through the top, -1 through the bottom) or wrapped in x: its unwrapped x takes moved = x before
// the remap - x after.
// One thread's part of a drift, a cache line apart from the next thread's.
struct alignas(64) DriftOutput {
  int escaped = 0;             // a particle left the cell (or became NaN): a blow-up
  double maxPeculiar2 = 0.0;   // the largest squared peculiar velocity
  std::vector<DriftEvent> events;  // room for one per particle; the first eventCount hold the
  std::size_t eventCount = 0;      // events, in increasing index
  void clear() {
    escaped = 0;
    maxPeculiar2 = 0.0;
    eventCount = 0;
  }
  void reserve(std::size_t particles) {
    if (events.size() < particles + 8) events.resize(particles + 8);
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
// to driftUnwrapped, with the events written to events (room for one per particle). The scalar
// kernel, and the tail of the vector ones.
template <bool kPendingKick>
inline DriftRecordsResult driftRecordsScalar(double* __restrict records,
                                             const double* __restrict force, const DriftParams& p,
                                             std::size_t begin, std::size_t end,
                                             DriftEvent* __restrict events) {
  DriftRecordsResult result{0, 0, 0.0};
  for (std::size_t i = begin; i < end; ++i) {
    const ParticleDrift d = driftParticle<kPendingKick>(records, force, p, i);
    result.maxPeculiar2 = std::max(result.maxPeculiar2, d.peculiar2);
    result.escaped |= d.escaped;
    if (d.crossed != 0.0 || !(d.moved == 0.0)) {
      events[result.events++] = {static_cast<std::int32_t>(i), d.moved, d.crossed};
    }
    storeRecord(records, i, d);
  }
  return result;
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
                           const DriftEvent* events, std::size_t eventCount) {
  const double invLength = p.invLength, jumpDt = p.jumpDt, length = p.length;
  std::size_t next = 0;  // the first event not below the particle at hand
  for (std::size_t word = begin / 64; word * 64 < end; ++word) {
    std::uint64_t bits = imageBits[word];
    if (word * 64 < begin) bits &= ~std::uint64_t{0} << (begin - word * 64);
    if ((word + 1) * 64 > end) bits &= (std::uint64_t{1} << (end - word * 64)) - 1;
    while (bits != 0) {
      const std::size_t i = word * 64 + static_cast<std::size_t>(__builtin_ctzll(bits));
      bits &= bits - 1;
      while (next < eventCount && static_cast<std::size_t>(events[next].index) < i) ++next;
      if (next < eventCount && static_cast<std::size_t>(events[next].index) == i) continue;
      ux[i] += 0.0 + std::nearbyint(uy[i] * invLength) * jumpDt;  // moved is +0
    }
  }
  for (std::size_t k = 0; k < eventCount; ++k) {
    const DriftEvent& e = events[k];
    const auto i = static_cast<std::size_t>(e.index);
    const double images = std::nearbyint(uy[i] * invLength);
    uy[i] += e.crossed * length;
    ux[i] += e.moved + images * jumpDt;
  }
}


// The fast drift of [begin, end): the records (by the engine's SIMD path), then the unwrapped
// coordinates.
inline void driftRange(const SimdKernels& kernels, bool pendingKick, const DriftArrays& a,
                       const std::uint64_t* imageBits, const DriftParams& p, std::size_t begin,
                       std::size_t end, DriftOutput& out) {
  out.reserve(end - begin);
  const DriftRecordsResult r =
      kernels.driftRecords(pendingKick, a.records, a.force, p, begin, end, out.events.data());
  out.eventCount = r.events;
  out.escaped |= r.escaped;
  out.maxPeculiar2 = std::max(out.maxPeculiar2, r.maxPeculiar2);
  driftUnwrapped(a.unwrapX, a.unwrapY, imageBits, p, begin, end, out.events.data(),
                 out.eventCount);
}

}  // namespace rheoband::particle
