#pragma once
// The one pair loop of the engine: conservative force of a potential functor, the overlap
// damping of eq. (2), and (only when asked) the per-particle virial, energy and contact counts.
// The Lees-Edwards minimum image comes from LeesEdwardsBox; across the y boundary the image of j
// moves with the velocity jump rate * L, which enters the damping.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "particle/box.hpp"
#include "particle/neighbor_list.hpp"
#include "particle/potential.hpp"
#include "particle/state.hpp"

namespace rheoband::particle {

// Per-particle pair sums of one force evaluation; each pair counted half on each particle.
struct PairSums {
  std::vector<double> virialXX, virialXY, virialYX, virialYY;  // sum 1/2 r_ij,a F_ij,b
  std::vector<double> energy;                                  // sum 1/2 V(r_ij)
  std::vector<double> repulsive, attractive;                   // 1/2 per contact
  void resize(std::size_t n) {
    for (auto* a : {&virialXX, &virialXY, &virialYX, &virialYY, &energy, &repulsive, &attractive}) {
      a->assign(n, 0.0);
    }
  }
};

struct ForceParams {
  double damping;    // b
  double rate;       // imposed shear rate, for the image velocity across the y boundary
  double sizeRatio;  // large / small diameter (small = 1)
};

// Per species pair (s_i + s_j = 0, 1, 2 for small-small, small-large, large-large): d_ij, 1/d_ij.
struct PairTable {
  double diameter[3];
  double invDiameter[3];
  explicit PairTable(double sizeRatio) {
    for (int k = 0; k < 3; ++k) {
      diameter[k] = 1.0 + 0.5 * k * (sizeRatio - 1.0);
      invDiameter[k] = 1.0 / diameter[k];
    }
  }
};

// Returns the index of a particle whose overlap passed the blow-up threshold, or -1.
// The loop is written without data-dependent branches except the rare minimum-image shifts:
// a list entry beyond the cutoff contributes an exact zero (mask), which costs less than the
// mispredicted branch it replaces.
template <class Potential, bool kSample>
long long computePairForces(const Potential& potential, const ForceParams& fp, ParticleState& s,
                            const LeesEdwardsBox& box, const NeighborList& list, PairSums* sums) {
  constexpr double kBlowUpOverlap = 0.1;  // r / d_ij below which the run is declared broken
  const std::size_t n = s.size();
  const double cut = potential.cutoff();
  const double jump = fp.rate * box.length();
  const double b = fp.damping;
  const PairTable table(fp.sizeRatio);
  const double* __restrict px = s.x.data();
  const double* __restrict py = s.y.data();
  const double* __restrict pvx = s.vx.data();
  const double* __restrict pvy = s.vy.data();
  const std::uint8_t* __restrict species = s.species.data();
  long long broken = -1;
#pragma omp parallel for schedule(static) reduction(max : broken) num_threads(engineThreads(n))
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = px[i], yi = py[i], vxi = pvx[i], vyi = pvy[i];
    const int si = species[i];
    double fxi = 0.0, fyi = 0.0;
    double wxx = 0.0, wxy = 0.0, wyx = 0.0, wyy = 0.0, e = 0.0, rep = 0.0, att = 0.0;
    double minX = 1.0;
    const std::int32_t* nb = list.neighbors(i);
    const std::int32_t count = list.count(i);
    for (std::int32_t k = 0; k < count; ++k) {
      const auto j = static_cast<std::size_t>(nb[k]);
      const auto mi = box.minimumImage(xi - px[j], yi - py[j]);
      const double r2 = mi.dx * mi.dx + mi.dy * mi.dy;
      const int pairType = si + species[j];
      const double dij = table.diameter[pairType];
      const double invD = table.invDiameter[pairType];
      const double rc = cut * dij;
      const bool inside = r2 < rc * rc;
      const double r = std::sqrt(r2);
      const double invR = 1.0 / r;
      const double x = r * invD;
      const bool overlap = x < 1.0;
      const double dvx = vxi - pvx[j] - mi.imageY * jump;
      const double dvy = vyi - pvy[j];
      const double damping = select(overlap, b * (dvx * mi.dx + dvy * mi.dy) * invR, 0.0);
      const double f = select(inside, potential.force(x, invD) - damping, 0.0);
      minX = std::min(minX, x);
      const double fx = f * mi.dx * invR, fy = f * mi.dy * invR;
      fxi += fx;
      fyi += fy;
      if constexpr (kSample) {
        if (inside) {
          wxx += 0.5 * mi.dx * fx;
          wxy += 0.5 * mi.dx * fy;
          wyx += 0.5 * mi.dy * fx;
          wyy += 0.5 * mi.dy * fy;
          e += 0.5 * potential.energy(x);
          (overlap || x == 1.0 ? rep : att) += 0.5;
        }
      }
    }
    if (minX < kBlowUpOverlap) broken = std::max(broken, static_cast<long long>(i));
    s.fx[i] = fxi;
    s.fy[i] = fyi;
    if constexpr (kSample) {
      sums->virialXX[i] = wxx;
      sums->virialXY[i] = wxy;
      sums->virialYX[i] = wyx;
      sums->virialYY[i] = wyy;
      sums->energy[i] = e;
      sums->repulsive[i] = rep;
      sums->attractive[i] = att;
    }
  }
  return broken;
}

}  // namespace rheoband::particle
