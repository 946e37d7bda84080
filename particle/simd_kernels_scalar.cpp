// The scalar path of simd_kernels.hpp, built for the baseline target: the reference every vector
// path matches bit for bit, and the engine on a CPU without AVX2. Each loop is branch-free (a
// kept pair or candidate advances the count): which pairs pass is unpredictable, and
// mispredictions would dominate.
#include <algorithm>
#include <cmath>

#include "particle/box.hpp"
#include "particle/drift.hpp"
#include "particle/potential.hpp"
#include "particle/simd_kernels.hpp"

namespace rheoband::particle {

namespace {

std::size_t selectNearPairsScalar(const NearPairInput& in, std::size_t begin, std::size_t end,
                                  const NearPairs& out) {
  const LeesEdwardsBox box = in.box;
  const double* __restrict rec = in.records;
  const double cut = in.cutoffFactor, jump = in.jump;
  std::size_t count = 0;
  for (std::size_t p = end; p-- > begin;) {
    const auto i = static_cast<std::size_t>(in.first[p]);
    const auto j = static_cast<std::size_t>(in.second[p]);
    const auto mi = box.minimumImage(rec[4 * i] - rec[4 * j], rec[4 * i + 1] - rec[4 * j + 1]);
    const double r2 = mi.dx * mi.dx + mi.dy * mi.dy;
    const double dij = in.pairCode != nullptr ? in.codeDiameter[in.pairCode[p]] : in.pairDiameter[p];
    const double rc = cut * dij;
    out.pair[count] = static_cast<std::int32_t>(p);
    out.dx[count] = mi.dx;
    out.dy[count] = mi.dy;
    out.dvx[count] = rec[4 * i + 2] - rec[4 * j + 2] - mi.imageY * jump;
    out.dvy[count] = rec[4 * i + 3] - rec[4 * j + 3];
    out.d[count] = dij;
    count += r2 < rc * rc ? 1 : 0;
  }
  return count;
}

// The generic kernel's arithmetic (pair_forces.hpp, pairKernel), term by term, for pairs inside
// the cutoff.
template <class Potential>
double nearPairForcesScalar(const Potential& pot, double b, std::size_t count,
                            const NearPairs& near, double* __restrict force) {
  double minX = 1.0;
  for (std::size_t c = 0; c < count; ++c) {
    const double dx = near.dx[c], dy = near.dy[c], dij = near.d[c];
    const double r2 = dx * dx + dy * dy;
    const double r = std::sqrt(r2);
    const double invRD = 1.0 / (r * dij);
    const double invR = invRD * dij;
    const double invD = invRD * r;
    const double x = r * invD;
    const double damping = x < 1.0 ? b * (near.dvx[c] * dx + near.dvy[c] * dy) * invR : 0.0;
    const double fOverR = (pot.force(x, invD) - damping) * invR;
    minX = std::min(minX, x);
    force[2 * c] = fOverR * dx;
    force[2 * c + 1] = fOverR * dy;
  }
  return minX;
}

double repulsiveForcesScalar(double damping, std::size_t count, const NearPairs& near,
                             double* force) {
  return nearPairForcesScalar(HarmonicRepulsion{}, damping, count, near, force);
}
double attractiveForcesScalar(double u, double damping, std::size_t count, const NearPairs& near,
                              double* force) {
  return nearPairForcesScalar(SoftAttraction{u}, damping, count, near, force);
}

DriftRecordsResult driftRecordsScalarPath(bool pendingKick, double* records, const double* force,
                                          const DriftParams& p, std::size_t begin,
                                          std::size_t end, DriftEvent* events) {
  return pendingKick ? driftRecordsScalar<true>(records, force, p, begin, end, events)
                     : driftRecordsScalar<false>(records, force, p, begin, end, events);
}

std::size_t keepListCandidatesScalar(const ListSearch& s, const ListCandidates& c, int begin,
                                     int end, std::int32_t* __restrict out) {
  const LeesEdwardsBox box = s.box;
  std::size_t found = 0;
  for (int k = begin; k < end; ++k) {
    const std::int32_t j = c.index[k];
    const auto mi = box.minimumImage(s.xi - c.x[k], s.yi - c.y[k]);
    const double rl = 0.5 * (s.di + c.d[k]) * s.cutoffFactor + s.skin;
    const bool keep = (j > s.self) & (mi.dx * mi.dx + mi.dy * mi.dy < rl * rl);
    out[found] = j;
    found += keep ? 1 : 0;
  }
  return found;
}

}  // namespace

const SimdKernels& scalarKernels() {
  static const SimdKernels kernels{SimdPath::kScalar,      selectNearPairsScalar,
                                   repulsiveForcesScalar,  attractiveForcesScalar,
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
