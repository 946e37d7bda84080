// The scalar path of simd_kernels.hpp, built for the baseline target: the reference every vector
// path matches bit for bit, and the engine on a CPU without AVX2. The list build's test is
// branch-free (a kept candidate advances the count): which candidates pass is unpredictable.
#include <algorithm>
#include <cmath>

#include "particle/box.hpp"
#include "particle/drift.hpp"
#include "particle/potential.hpp"
#include "particle/simd_kernels.hpp"

namespace rheoband::particle {

namespace {

// The generic kernel's arithmetic (pair_forces.hpp, pairKernel), term by term, on each listed
// pair; the pairs inside the cutoff are kept.
template <class Potential>
std::size_t nearPairForcesScalar(const Potential& pot, double b, const NearPairInput& in,
                                 std::size_t begin, std::size_t end, const NearPairs& scratch,
                                 double* __restrict force, double& minXOut) {
  const LeesEdwardsBox box = in.box;
  const double* __restrict rec = in.records;
  std::int32_t* __restrict nearFirst = scratch.first;
  std::int32_t* __restrict nearSecond = scratch.second;
  const double cut = in.cutoffFactor, jump = in.jump;
  double minX = minXOut;
  std::size_t count = 0;
  for (std::size_t p = end; p-- > begin;) {
    const auto i = static_cast<std::size_t>(in.first[p]);
    const auto j = static_cast<std::size_t>(in.second[p]);
    const auto mi = box.minimumImage(rec[4 * i] - rec[4 * j], rec[4 * i + 1] - rec[4 * j + 1]);
    const double r2 = mi.dx * mi.dx + mi.dy * mi.dy;
    const double dij = in.pairCode != nullptr ? in.codeDiameter[in.pairCode[p]] : in.pairDiameter[p];
    const double rc = cut * dij;
    const double r = std::sqrt(r2);
    const double invRD = 1.0 / (r * dij);
    const double invR = invRD * dij;
    const double invD = invRD * r;
    const double x = r * invD;
    minX = std::min(minX, x);
    if (!(r2 < rc * rc)) continue;
    const double dvx = rec[4 * i + 2] - rec[4 * j + 2] - mi.imageY * jump;
    const double dvy = rec[4 * i + 3] - rec[4 * j + 3];
    const double damping = x < 1.0 ? b * (dvx * mi.dx + dvy * mi.dy) * invR : 0.0;
    const double fOverR = (pot.force(x, invD) - damping) * invR;
    nearFirst[count] = in.first[p];
    nearSecond[count] = in.second[p];
    force[2 * count] = fOverR * mi.dx;
    force[2 * count + 1] = fOverR * mi.dy;
    ++count;
  }
  minXOut = minX;
  return count;
}

std::size_t repulsivePairsScalar(double damping, const NearPairInput& in, std::size_t begin,
                                 std::size_t end, const NearPairs& scratch, double* force,
                                 double& minX) {
  return nearPairForcesScalar(HarmonicRepulsion{}, damping, in, begin, end, scratch, force, minX);
}
std::size_t attractivePairsScalar(double u, double damping, const NearPairInput& in,
                                  std::size_t begin, std::size_t end, const NearPairs& scratch,
                                  double* force, double& minX) {
  return nearPairForcesScalar(SoftAttraction{u}, damping, in, begin, end, scratch, force, minX);
}

DriftRecordsResult driftRecordsScalarPath(bool pendingKick, double* records, const double* force,
                                          const DriftParams& p, std::size_t begin,
                                          std::size_t end, DriftEvent* events) {
  return pendingKick ? driftRecordsScalar<true>(records, force, p, begin, end, events)
                     : driftRecordsScalar<false>(records, force, p, begin, end, events);
}

std::size_t keepListCandidatesScalar(const ListSearch& s, const ListCandidates& c,
                                     const ListRange* ranges, std::size_t rangeCount,
                                     std::int32_t* __restrict out) {
  const LeesEdwardsBox box = s.box;
  std::size_t found = 0;
  for (std::size_t r = 0; r < rangeCount; ++r) {
    for (int k = ranges[r].begin; k < ranges[r].end; ++k) {
      const std::int32_t j = c.index[k];
      const auto mi = box.minimumImage(s.xi - c.x[k], s.yi - c.y[k]);
      const double rl = 0.5 * (s.di + c.d[k]) * s.cutoffFactor + s.skin;
      const bool keep = (j > s.self) & (mi.dx * mi.dx + mi.dy * mi.dy < rl * rl);
      out[found] = j;
      found += keep ? 1 : 0;
    }
  }
  return found;
}

}  // namespace

const SimdKernels& scalarKernels() {
  static const SimdKernels kernels{SimdPath::kScalar, repulsivePairsScalar, attractivePairsScalar,
                                   driftRecordsScalarPath, keepListCandidatesScalar};
  return kernels;
}

const SimdKernels& simdKernels(SimdPath path) {
  switch (path) {
    case SimdPath::kAvx2:
      return avx2Kernels();
    case SimdPath::kAvx512:
      return avx512Kernels();
    case SimdPath::kScalar:
      break;
  }
  return scalarKernels();
}

}  // namespace rheoband::particle
