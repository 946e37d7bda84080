#pragma once
// The steady banded state under an imposed mean rate (docs/continuum.md, "Derivations"): KINSOL
// with a band Jacobian on the reflection-reduced half period [0, H], H = L / (2 n): unknowns are
// the velocity fluctuation u at the nodes (u = 0 at both ends, so the mean rate is exact), the
// rates are the point values g_i = Gamma + (u_i - u_{i-1})/h at the cell centres, the walls are
// mirror planes (g' = 0), and the cell stresses use fourth-order differences. The fast band sits at
// the left wall; the full-period profile is the mirror image repeated.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "continuum/equal_area.hpp"
#include "continuum/flow_curve.hpp"
#include "continuum/gradient.hpp"

namespace rheoband::continuum {

struct SteadyProblem {
  std::shared_ptr<const FlowCurve> curve;
  Gradient gradient;
  double height = 10.0;  // L, the period in y
  double rate = 1.0;     // Gamma, the imposed mean rate
};

struct SteadyOptions {
  int cells = 0;                // over the full period L; 0: choose from cellsPerWidth
  double cellsPerWidth = 12.0;  // target w / h when cells == 0
  int bandPairs = 1;            // n: the half period is L / (2 n)
  double tolerance = 1e-12;     // max |stress difference| / stress scale (floored at round-off)
  int maxIterations = 200;
  // Newton iterations per Jacobian: 1 is full Newton; more reuse the band LU (modified Newton,
  // cheaper per iteration; KINSOL refreshes the Jacobian when convergence stalls).
  int maxSetupCalls = 1;
  // Grid clustering at the interface: 0 is the uniform grid; B > 0 maps y = Y(xi) with density
  // dxi/dy = 1 + B sech^2((y - y0)/l), l = clusterWidth w (and mirror images), uniform in xi,
  // fourth order in xi. `cells` then counts xi cells; cellsPerWidth targets the finest spacing.
  double clustering = 0.0;
  double clusterWidth = 4.0;
  // When Newton from the guess fails, relax the guess (IDA) and polish; off: report the failure.
  bool relaxationFallback = true;
};

struct SteadyResult {
  bool banded = false;
  bool converged = false;
  std::string message;                // why not banded, or what went wrong
  std::vector<std::string> warnings;  // e.g. an under-resolved interface
  double rate = 0.0;                  // Gamma
  double selectedStress = 0.0;        // mean of the cell stresses
  double stressSpread = 0.0;          // max - min of the cell stresses
  double residual = 0.0;              // max |F| / stress scale at exit
  double rateLow = 0.0;               // slowest and fastest rate of the profile (the plateaus)
  double rateHigh = 0.0;
  double fractionHigh = 0.0;          // fluid fraction from the interface positions
  double fractionHighLever = 0.0;     // (Gamma - rateLow) / (rateHigh - rateLow)
  std::vector<double> interfaces;     // positions in the full-period profile below
  double interfaceWidth = 0.0;        // w of g_m + delta tanh((y - y0)/w), by the integral rule
  double slopeWidth = 0.0;            // (rateHigh - rateLow) / (2 max |g'|)
  std::optional<Binodal> construction;  // the local equal-area pair, for reference
  // Statistics.
  int cells = 0;            // over the full period
  double cellsPerWidth = 0.0;
  long newtonIterations = 0;
  long functionEvaluations = 0;
  long jacobianEvaluations = 0;
  int solverFlag = 0;        // KINSOL's return flag of the last solve
  long relaxationSteps = 0;  // > 0 when Newton needed the relaxation fallback
  double wallSeconds = 0.0;
  // The profile over one full period [0, L), fast band centred at L / (2n) for n = 1, and the
  // half-period solution (cell-centre rates, fast band at y = 0) for continuation.
  std::vector<double> y;
  std::vector<double> g;
  std::vector<double> halfRates;
  std::vector<double> halfY;         // their positions in [0, L/(2n)]
  std::vector<double> halfJacobian;  // dy/dxi at the cells (1 on the uniform grid)
  double halfSpacing = 0.0;          // the xi spacing
};

// Throws std::invalid_argument for L <= 0, kappa <= 0 (anywhere in the rate range of the
// problem), Gamma outside the curve's valid range, too few cells. A monotonic curve or a rate
// outside the binodal is a result with banded = false, not an error.
// `previous`: a banded state of the same problem at another rate, used (interface moved by the
// lever rule) as the initial guess instead of the tanh.
SteadyResult solveSteady(const SteadyProblem& problem, const SteadyOptions& options = {},
                         const SteadyResult* previous = nullptr);

// Several rates with continuation: starts from the rate nearest the middle of the plateau and
// walks outwards, seeding each solve with the previous profile (interface moved by the lever
// rule) and halving the step on failure. Results are returned in the order of `rates`.
std::vector<SteadyResult> solveSteadySweep(const SteadyProblem& problem,
                                           const std::vector<double>& rates,
                                           const SteadyOptions& options = {});

// Checks shared by all solvers: L > 0, kappa0 > 0, kappa(g) > 0 at the given rates, Gamma in the
// curve's valid range. One-line std::invalid_argument naming the scene key.
void validateProblem(const SteadyProblem& problem);

}  // namespace rheoband::continuum
