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
  double damping;  // b
  double rate;     // imposed shear rate, for the image velocity across the y boundary
};

// Returns the index of a particle whose overlap passed the blow-up threshold, or -1.
template <class Potential, bool kSample>
long long computePairForces(const Potential& potential, const ForceParams& fp, ParticleState& s,
                            const LeesEdwardsBox& box, const NeighborList& list, PairSums* sums) {
  constexpr double kBlowUpOverlap = 0.1;  // r / d_ij below which the run is declared broken
  const std::size_t n = s.size();
  const double cut = potential.cutoff();
  const double jump = fp.rate * box.length();
  const bool damped = fp.damping > 0.0;
  long long broken = -1;
#pragma omp parallel for schedule(static) reduction(max : broken)
  for (std::size_t i = 0; i < n; ++i) {
    const double xi = s.x[i], yi = s.y[i], vxi = s.vx[i], vyi = s.vy[i], di = s.diameter[i];
    double fxi = 0.0, fyi = 0.0;
    double wxx = 0.0, wxy = 0.0, wyx = 0.0, wyy = 0.0, e = 0.0, rep = 0.0, att = 0.0;
    const std::int32_t* nb = list.neighbors(i);
    const std::int32_t count = list.count(i);
    for (std::int32_t k = 0; k < count; ++k) {
      const auto j = static_cast<std::size_t>(nb[k]);
      const auto mi = box.minimumImage(xi - s.x[j], yi - s.y[j]);
      const double r2 = mi.dx * mi.dx + mi.dy * mi.dy;
      const double dij = 0.5 * (di + s.diameter[j]);
      const double rc = cut * dij;
      if (r2 >= rc * rc) continue;
      const double r = std::sqrt(r2);
      const double invR = 1.0 / r;
      const double invD = 1.0 / dij;
      const double x = r * invD;
      double f = potential.force(x, invD);
      if (x < 1.0) {
        if (damped) {
          const double dvx = vxi - s.vx[j] - mi.imageY * jump;
          const double dvy = vyi - s.vy[j];
          f -= fp.damping * (dvx * mi.dx + dvy * mi.dy) * invR;
        }
        if (x < kBlowUpOverlap) broken = std::max(broken, static_cast<long long>(i));
      }
      const double fx = f * mi.dx * invR, fy = f * mi.dy * invR;
      fxi += fx;
      fyi += fy;
      if constexpr (kSample) {
        wxx += 0.5 * mi.dx * fx;
        wxy += 0.5 * mi.dx * fy;
        wyx += 0.5 * mi.dy * fx;
        wyy += 0.5 * mi.dy * fy;
        e += 0.5 * potential.energy(x);
        (x <= 1.0 ? rep : att) += 0.5;
      }
    }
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
