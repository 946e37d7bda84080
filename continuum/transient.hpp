#pragma once
// Transient solvers on the full periodic domain [0, L) with N cells
// (docs/continuum.md, "Derivations"):
//  - relaxConstrained: the mean-constrained Allen-Cahn relaxation
//      tau dg_i/dt = Sigma - s_i(g),   Sigma = mean_i s_i(g)
//    with IDA (g differential, Sigma algebraic, index 1) and KLU on the sparse Jacobian
//    (periodic pentadiagonal + dense Sigma row and column). Its discrete Lyapunov functional
//    decreases monotonically; mean(g) is conserved to the solver tolerance. With an imposed
//    stress the Sigma row becomes Sigma = Sigma_imposed and the mean is free (front motion).
//  - integrateMomentum: Dhont's momentum form rho du_i/dt = (s_i - s_{i-1})/h in the velocity
//    fluctuation u at the nodes, g_i = Gamma + (u_{i+1} - u_i)/h, with CVODE BDF and KLU on the
//    analytic Jacobian (periodic band of half-width 3); mean(g) is exactly Gamma.
// The cell stresses s_i are the fourth-order ones of continuum/stencil.hpp.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "continuum/steady.hpp"

namespace rheoband::continuum {

struct TransientOptions {
  double timeScale = 1.0;     // tau (relaxation) or rho (momentum)
  double endTime = 100.0;
  std::vector<double> outputTimes;  // record at these times (sorted); empty: 64 log-spaced
  double relativeTolerance = 1e-8;
  double absoluteTolerance = 1e-10;  // scaled by the rate scale (g) and the stress scale (Sigma)
  double steadyTolerance = 0.0;      // > 0: stop once max |s_i - Sigma| / stress scale is below
  long maxSteps = 1000000;
  bool keepSnapshots = true;
  std::optional<double> imposedStress;  // relaxConstrained only
};

struct TransientResult {
  std::vector<double> times;
  std::vector<double> stress;    // Sigma(t) (relaxation) or mean s (momentum)
  std::vector<double> meanRate;  // mean(g)(t)
  std::vector<double> residual;  // max |s_i - mean s| / stress scale
  std::vector<std::vector<double>> snapshots;  // g at each output time (if kept)
  std::vector<double> y, g;      // cell centres and the final profile
  bool reachedSteady = false;
  long steps = 0;
  long residualEvaluations = 0;
  long jacobianEvaluations = 0;
  long linearIterations = 0;  // iterative linear solvers only (integrateMomentumSpectral)
  double wallSeconds = 0.0;
  std::string message;
};

// Smooth, reproducible perturbation of zero mean and max |.| = 1: `modes` cosines with amplitudes
// and phases from a 64-bit Mersenne twister seeded with `seed` (bit-identical on every platform).
std::vector<double> seededPerturbation(int cells, std::uint64_t seed, int modes = 4);

// g0 has N cells on [0, L); its mean is the imposed rate (the problem's rate is not used).
TransientResult relaxConstrained(const SteadyProblem& problem, std::vector<double> g0,
                                 const TransientOptions& options);
TransientResult integrateMomentum(const SteadyProblem& problem, std::vector<double> g0,
                                  const TransientOptions& options);

// Positions in [0, L) where a periodic profile crosses `level` (cubic interpolation).
std::vector<double> crossings(const std::vector<double>& g, double height, double level);

// Front velocity under an imposed stress: starting from the steady banded state of `problem`
// (one band pair), the relaxation with Sigma = imposedStress runs for `duration` (in units of
// tau); returns d y / dt of the front at the upper edge of the fast band (> 0: the fast band
// grows). Sign change exactly at the selected stress (docs/continuum.md, "Derivations").
double frontVelocity(const SteadyProblem& problem, double imposedStress, double duration,
                     const SteadyOptions& grid = {});

}  // namespace rheoband::continuum
