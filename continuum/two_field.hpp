#pragma once
// The two-field (flow-concentration) model on a measured surface (docs/continuum.md,
// "Two-field model"). Fields gdot(y) and phi(y), periodic in y with period L:
//   sigma(gdot, phi) - kappa gdot''   = Sigma
//   P(gdot, phi)     - kappa_phi phi'' = Pi
//   mean(gdot) = Gamma,  mean(phi) = phi_bar
// Unknowns gdot(y), phi(y), Sigma, Pi.
//
// * selectConstantPressure: the semi-analytic selection for kappa_phi = 0. The density is local,
//   P(gdot, phi_Pi(gdot)) = Pi, the bands sit on the constant-pressure curve
//   sigma_Pi(gdot) = sigma(gdot, phi_Pi(gdot)) at its equal-area pair, and the two lever rules
//   (rate and density) fix Pi and the fluid fraction. It seeds the PDE solve and checks it.
// * solveTwoField: KINSOL on the reflection-reduced half period with a band Jacobian.
// * integrateTwoField: the transient (momentum and continuity) on the full period, CVODE BDF.
// * bootstrapSelection: the selection's spread under a parametric bootstrap of the grid.
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "continuum/flow_curve.hpp"
#include "continuum/surface.hpp"

namespace rheoband::continuum {

struct TwoFieldProblem {
  std::shared_ptr<const FlowSurface> surface;
  double kappa = 1e-2;     // gradient coefficient of the rate (constant)
  double kappaPhi = 0.0;   // gradient coefficient of the density, >= 0
  double height = 10.0;    // L
  double rate = 1.0;       // Gamma
  double phiMean = 0.0;    // phi_bar
};

// sigma(gdot, phi_bar): the constant-volume curve (what the one-field model uses on a surface).
class ConstantVolumeCurve final : public FlowCurve {
 public:
  ConstantVolumeCurve(std::shared_ptr<const FlowSurface> surface, double phi);
  double stress(double g) const override { return surface_->stress(g, phi_).value; }
  double slope(double g) const override { return surface_->stress(g, phi_).dRate; }
  std::string name() const override { return "surface_constant_volume"; }
  std::map<std::string, double> parameters() const override;
  std::pair<double, double> validRange() const override;
  double rateScale() const override;

 private:
  std::shared_ptr<const FlowSurface> surface_;
  double phi_;
};

// sigma_Pi(gdot) = sigma(gdot, phi_Pi(gdot)) with P(gdot, phi_Pi(gdot)) = Pi. The slope follows
// from implicit differentiation: d phi_Pi / d gdot = -P_gdot / P_phi.
class ConstantPressureCurve final : public FlowCurve {
 public:
  ConstantPressureCurve(std::shared_ptr<const FlowSurface> surface, double pressure);
  double stress(double g) const override;
  double slope(double g) const override;
  std::string name() const override { return "surface_constant_pressure"; }
  std::map<std::string, double> parameters() const override { return {{"pressure", pressure_}}; }
  std::pair<double, double> validRange() const override;
  double rateScale() const override;
  // phi_Pi(gdot): the root of P(gdot, phi) = Pi with P_phi > 0 there (beyond the phi axis on the
  // surface's linear continuation); NaN when there is none.
  double phiAt(double g) const;
  double pressure() const { return pressure_; }

 private:
  std::shared_ptr<const FlowSurface> surface_;
  double pressure_;
};

// A band state on the surface and the derivatives the selection depends on.
struct BandState {
  double rate = 0.0, phi = 0.0;
  SurfaceValue stress, pressure;  // values and first derivatives there
};

struct TwoFieldSelection {
  bool banded = false;
  // false: no admissible state at all (the homogeneous flow or a band would need
  // dP/dphi <= 0: cavitation or cracking); `inadmissible` says why.
  bool admissible = true;
  std::string message;
  std::string inadmissible;
  std::vector<std::string> warnings;  // band states outside the surface's grid (extrapolated)
  double rate = 0.0, phiMean = 0.0;
  double stress = 0.0, pressure = 0.0;   // Sigma and Pi
  double rateLow = 0.0, rateHigh = 0.0;  // the equal-area pair of sigma_Pi (Gamma when flat)
  double phiLow = 0.0, phiHigh = 0.0;    // phi of the slow and of the fast band (phi_bar when flat)
  double fractionHigh = 0.0;             // fluid fraction, (Gamma - rateLow) / (rateHigh - rateLow)
  BandState slow, fast;                  // equal to the homogeneous state when flat
};

// kappa_phi = 0. `pressureHint` (e.g. the nominal Pi when resampling) is tried first.
TwoFieldSelection selectConstantPressure(
    std::shared_ptr<const FlowSurface> surface, double rate, double phiMean,
    double pressureHint = std::numeric_limits<double>::quiet_NaN());

struct TwoFieldOptions {
  int cells = 0;                // over the full period; 0: from cellsPerWidth
  double cellsPerWidth = 12.0;  // target w / h when cells == 0
  int bandPairs = 1;
  double tolerance = 1e-11;     // max residual relative to the stress and pressure scales
  int maxIterations = 200;
};

struct TwoFieldResult {
  bool banded = false;
  bool converged = false;
  std::string message;
  std::vector<std::string> warnings;
  double rate = 0.0, phiMean = 0.0;
  double selectedStress = 0.0;    // mean of the cell stresses (Sigma)
  double selectedPressure = 0.0;  // mean of the cell pressures (Pi)
  double stressSpread = 0.0, pressureSpread = 0.0;  // max - min over the cells
  double residual = 0.0;
  double rateLow = 0.0, rateHigh = 0.0;  // the profile's extremes, at the mirror planes
  double phiLow = 0.0, phiHigh = 0.0;    // phi of the slow and of the fast band, same places
  double fractionHigh = 0.0;             // fluid fraction from the interface positions
  double interfaceWidth = 0.0;           // of the rate profile (integral rule)
  std::vector<double> interfaces;
  std::optional<TwoFieldSelection> construction;  // the constant-pressure selection
  int cells = 0;
  double cellsPerWidth = 0.0;
  long newtonIterations = 0, functionEvaluations = 0;
  int solverFlag = 0;
  double wallSeconds = 0.0;
  std::vector<double> y, g, phi;                 // full period, fast band centred at L/(2n)
  std::vector<double> halfRates, halfPhi;        // half period, fast band at y = 0
  double halfSpacing = 0.0;
};

// Throws std::invalid_argument for L <= 0, kappa <= 0, kappa_phi < 0, phi_bar outside the
// surface's phi range, Gamma outside [0, highest rate], too few cells.
void validateTwoField(const TwoFieldProblem& problem);
TwoFieldResult solveTwoField(const TwoFieldProblem& problem, const TwoFieldOptions& options = {});

struct TwoFieldTransientOptions {
  double density = 1.0;    // rho of rho du/dt = d sigma_xy / dy
  double mobility = 1.0;   // M of dphi/dt = d/dy [M d(P - kappa_phi phi'')/dy] (constant)
  double endTime = 100.0;
  std::vector<double> outputTimes;  // empty: 48 log-spaced
  double relativeTolerance = 1e-8;
  double absoluteTolerance = 1e-10;  // scaled by the rate and density scales
  double steadyTolerance = 0.0;      // > 0: stop when both stress and pressure spreads are below
                                     // this fraction of their scales
  long maxSteps = 200000;
};

struct TwoFieldTransientResult {
  std::vector<double> times;
  std::vector<double> stress, pressure;  // mean cell stress and pressure
  std::vector<double> phiContrast;       // max - min of phi
  std::vector<double> meanRate, meanPhi;
  std::vector<double> residual;          // max of the two relative spreads
  std::vector<double> y, g, phi;         // the final profiles (cell centres)
  bool reachedSteady = false;
  long steps = 0;
  double wallSeconds = 0.0;
  std::string message;
};

// g0 and phi0: N cells on [0, L) (N >= 16); the mean of g0 is replaced by Gamma exactly (the
// rates are Gamma + du/dy of a periodic u) and mean(phi) is conserved (flux form).
TwoFieldTransientResult integrateTwoField(const TwoFieldProblem& problem,
                                          const std::vector<double>& g0,
                                          const std::vector<double>& phi0,
                                          const TwoFieldTransientOptions& options);

struct Spread {
  double mean = 0.0;
  double sd = 0.0;  // sample standard deviation
};
struct BandDerivatives {
  Spread dPressureDPhi, dPressureDRate, dStressDPhi;
};
struct SelectionBootstrap {
  int samples = 0;
  int banded = 0;  // samples whose selection bands
  Spread stress, pressure, phiLow, phiHigh, fractionHigh, densityContrast;  // banded samples
  BandDerivatives slow, fast;                                               // banded samples
  // Per sample, the two-field selection minus the one-field (constant-volume equal-area) answer.
  Spread stressShift, fractionShift;
};

// Parametric bootstrap of the grid values by their SEMs (resampleSurface with seeds
// seed, seed + 1, ...), each resampled surface giving its own selection.
SelectionBootstrap bootstrapSelection(const SurfaceGrid& grid, double rate, double phiMean,
                                      int samples, std::uint64_t seed,
                                      double pressureHint = std::numeric_limits<double>::quiet_NaN());

}  // namespace rheoband::continuum
