#pragma once
// Pair potentials of the paper's model (Irani, Chaudhuri, Heussinger, eq. 1), as small functors.
// Distances enter as x = r / d_ij with d_ij = (d_i + d_j) / 2; epsilon = 1.
// force(x, invD) returns -dV/dr (positive = repulsive); energy(x) returns V.
// The neighbour loop, the virial and the minimum image are written once in pair_forces.hpp.

namespace rheoband::particle {

// u = 0: V = (1 - x)^2 for x < 1. No attraction branch is evaluated.
struct HarmonicRepulsion {
  double cutoff() const { return 1.0; }  // in units of d_ij
  double force(double x, double invD) const { return 2.0 * (1.0 - x) * invD; }
  double energy(double x) const { return (1.0 - x) * (1.0 - x); }
};

// u > 0, eq. (1):
//   V = (1 - x)^2 - 2 u^2      for x < 1 + u
//   V = -(1 + 2u - x)^2        for 1 + u <= x < 1 + 2u
// V and -dV/dr are continuous at x = 1 + u (V = -u^2, force = -2u/d) and vanish at 1 + 2u.
struct SoftAttraction {
  double u;
  double cutoff() const { return 1.0 + 2.0 * u; }
  double force(double x, double invD) const {
    // both branches evaluated and blended: the pair loop vectorizes
    return x < 1.0 + u ? 2.0 * (1.0 - x) * invD : -2.0 * (1.0 + 2.0 * u - x) * invD;
  }
  double energy(double x) const {
    const double gap = 1.0 + 2.0 * u - x;
    return x < 1.0 + u ? (1.0 - x) * (1.0 - x) - 2.0 * u * u : -gap * gap;
  }
};

}  // namespace rheoband::particle
