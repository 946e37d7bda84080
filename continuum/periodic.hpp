#pragma once
// Full-periodic verification path for the steady state (docs/continuum.md, "Derivations"):
// Newton (KINSOL) on the whole period with a sparse Jacobian factored by KLU. Unknowns: the cell
// rates g_0..g_{N-1}, the stress Sigma and a drift c; equations:
//   s_i(g) - Sigma + c (D1 g)_i = 0      (N, the fourth-order cell stresses)
//   mean(g) - Gamma = 0                 (the imposed mean rate; replaces the gauge of u)
//   sum_i sin(2 pi (y_i - y_c)/L) (g_i - Gamma) = 0   (phase condition: the first Fourier mode
//                                       of the band pattern is centred at y_c; pins translation)
// The phase row is dense like the mean row on purpose: with a single-cell phase condition KLU's
// threshold pivoting meets the near-null translation modes of sharp interfaces without a usable
// pivot and returns garbage steps (a dense LU of the same matrix is fine). The drift c keeps the
// system square; it must come out zero (multiply by g' and sum). This path shares only the
// stencil with the reduced solver, so agreement checks the reduction.
#include <vector>

#include "continuum/steady.hpp"

namespace rheoband::continuum {

struct PeriodicResult {
  bool converged = false;
  int flag = 0;           // KINSOL's return flag
  double selectedStress = 0.0;
  double drift = 0.0;     // c; zero at a true steady state
  double residual = 0.0;  // max |equation| / its scale
  long newtonIterations = 0;
  std::vector<double> g;  // N cell rates on [0, L)
};

// g0: the initial guess (N cells on [0, L), N >= 16); bandCentre: y_c, for one band pair the
// centre of the fast band (or of the slow one).
PeriodicResult solvePeriodic(const SteadyProblem& problem, const std::vector<double>& g0,
                             double bandCentre, double tolerance = 1e-11);

}  // namespace rheoband::continuum
