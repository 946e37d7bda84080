#pragma once
// The engine's hot kernels, one table per SIMD path. Each path lives in its own translation
// unit built for its own target (simd_kernels_scalar.cpp: the baseline; _avx2.cpp: -mavx2;
// _avx512.cpp: -mavx512f -mavx512vl), so one binary runs on any x86-64 and takes the widest path
// the CPU offers (simd_path.hpp). The kernels see raw arrays only: no library template is
// instantiated in a target-specific unit, so none can leak wide instructions into baseline code.
//
// Every path does the same IEEE operations in the same order as the generic pair kernel of
// pair_forces.hpp and the drift of drift.hpp (no FMA anywhere: -ffp-contract=off), so every path
// gives the same bits; tests/particle/test_simd_paths.cpp compares them.
#include <cstddef>
#include <cstdint>

#include "particle/box.hpp"
#include "particle/simd_path.hpp"

namespace rheoband::particle {

// The packed pair kernel's input: the listed pairs and the particles' records.
struct NearPairInput {
  const double* records;  // (x, y, vx, vy) per particle, 32-byte aligned
  const std::int32_t *first, *second;
  const double* pairDiameter;    // d_ij per pair
  const std::uint8_t* pairCode;  // or null: d_ij = codeDiameter[pairCode[p]] (8 spare codes)
  const double* codeDiameter;    // four entries
  std::size_t pairCount;         // of the whole list: no vector reads past it
  LeesEdwardsBox box;
  double cutoffFactor;  // pair cutoff in units of d_ij
  double jump;          // velocity of the image one period up
};
// Output and scratch of the packed pair kernel for a chunk: the particles of its near pairs
// (inside the cutoff) and, for kernels that select first and compute after, their list indices,
// separations, relative velocities and d_ij. Each array has room for the chunk's listed pairs plus 8 spare slots
// (whole-vector stores and padded tails).
struct NearPairs {
  std::int32_t *first, *second;  // the near pairs' particles, as listed
  std::int32_t* pair;            // list indices, for kernels that select before they compute
  double *dx, *dy, *dvx, *dvy, *d;
};
// One thread's part of a drift: the escape flag, the largest squared peculiar velocity and the
// particles whose step crossed the y boundary or wrapped in x (events, room for one per particle).
struct DriftEvent {
  std::int32_t index;
  double moved, crossed;
};
struct DriftParams {
  double dt, half, length, offset, jump, invLength, jumpDt;
  double rate;  // of the imposed shear, for the peculiar velocity
};
struct DriftRecordsResult {
  std::size_t events;
  int escaped;
  double maxPeculiar2;
};
// A particle's candidate partners of the list build: arrays in cell order, and the contiguous
// ranges [begin, end) of them that its cell's neighbour rows cover.
struct ListCandidates {
  const std::int32_t* index;
  const double *x, *y, *d;
};
struct ListRange {
  int begin, end;
};
struct ListSearch {
  double xi, yi, di;
  std::int32_t self;          // partners of higher index only
  double cutoffFactor, skin;  // r_list = d_ij cutoffFactor + skin
  LeesEdwardsBox box;
};

struct SimdKernels {
  SimdPath path;
  // The packed pair kernel: the pairs [begin, end) of the half list, walked backwards; those
  // inside the cutoff leave their particles in scratch.first and scratch.second and their force
  // on the first particle in force ((fx, fy) of near pair c at 2 c, 2 c + 1), in decreasing list
  // order.
  // Returns their count; minX becomes the smaller of itself and the pairs' smallest r / d_ij.
  // scratch and force have room for end - begin + 8 pairs. Harmonic repulsion (u = 0) or
  // eq. (1), u > 0.
  std::size_t (*repulsivePairs)(double damping, const NearPairInput& in, std::size_t begin,
                                std::size_t end, const NearPairs& scratch, double* force,
                                double& minX);
  std::size_t (*attractivePairs)(double u, double damping, const NearPairInput& in,
                                 std::size_t begin, std::size_t end, const NearPairs& scratch,
                                 double* force, double& minX);
  // The drift of the records of [begin, end) (drift.hpp, driftRecords), with or without the
  // pending closing kick; events in increasing index.
  DriftRecordsResult (*driftRecords)(bool pendingKick, double* records, const double* force,
                                     const DriftParams& p, std::size_t begin, std::size_t end,
                                     DriftEvent* events);
  // The list build's test of a particle's candidates in `ranges`: the indices of those of higher
  // index within r_list go to out (room for the candidates + 8), range by range; returns their
  // count.
  std::size_t (*keepListCandidates)(const ListSearch& s, const ListCandidates& c,
                                    const ListRange* ranges, std::size_t rangeCount,
                                    std::int32_t* out);
};

const SimdKernels& scalarKernels();
const SimdKernels& avx2Kernels();
const SimdKernels& avx512Kernels();
// The table of a path, and of the engine's path (engineSimdPath()).
const SimdKernels& simdKernels(SimdPath path);
inline const SimdKernels& engineKernels() { return simdKernels(engineSimdPath()); }

}  // namespace rheoband::particle
