#pragma once
// A measured phi x gdot surface: the shear stress sigma_xy(gdot, phi) and the pressure
// P(gdot, phi) on a grid of volume fractions and rates, and a smooth interpolant of both with
// continuous first derivatives (docs/continuum.md, "Two-field model").
//
// Interpolant: the tensor product of two not-a-knot cubic splines, one in phi and one in gdot
// (the rate itself, not its logarithm). Not-a-knot splines reproduce cubic polynomials exactly
// on any grid, uniform or not, so an analytic surface that is cubic in each variable is
// reproduced to round-off; the rate coordinate reaches gdot = 0, where a slow band sits.
// Outside the grid each spline continues linearly with its end value and slope (C1). Below the
// lowest rate the stress is additionally multiplied by (1 - exp(-gdot / eps)), eps = 1e-2 of
// the lowest rate (Papanastasiou), so that sigma(0, phi) = 0 and a slow band is a band at
// gdot ~ eps; at the grid rates the factor differs from 1 by less than 1e-43.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace rheoband::continuum {

// The grid data of a surface (the typed form of surface.json). Rows are volume fractions.
struct SurfaceGrid {
  std::vector<double> phi;   // m, strictly increasing
  std::vector<double> rate;  // n, strictly increasing, >= 0
  std::vector<std::vector<double>> stressXy;     // [m][n]
  std::vector<std::vector<double>> pressure;     // [m][n]
  std::vector<std::vector<double>> stressXySem;  // [m][n], >= 0 (may be empty: no uncertainty)
  std::vector<std::vector<double>> pressureSem;  // [m][n], >= 0 (may be empty)
};

// Throws std::invalid_argument (one line, naming `where` and the field) for grids with fewer
// than 2 volume fractions or 2 rates, non-increasing axes, negative rates, ragged or
// non-finite tables, negative SEMs.
void validateSurfaceGrid(const SurfaceGrid& grid, const std::string& where = "surface");

// A value and its two first derivatives.
struct SurfaceValue {
  double value = 0.0;
  double dRate = 0.0;  // d / d gdot
  double dPhi = 0.0;   // d / d phi
};

// A not-a-knot cubic spline on increasing knots, as cardinal weights: s(x) = sum_i w_i(x) y_i.
// Linear continuation outside the knots. 2 knots: a line; 3 knots: the parabola.
class CardinalSpline {
 public:
  CardinalSpline() = default;
  explicit CardinalSpline(std::vector<double> knots);
  int size() const { return static_cast<int>(x_.size()); }
  const std::vector<double>& knots() const { return x_; }
  // Weights of the value and of the first derivative at x (each of size(), overwritten).
  void weights(double x, double* value, double* slope) const;

 private:
  std::vector<double> x_;
  std::vector<double> k_;  // n x n, row-major: second derivatives at the knots = K y
};

class FlowSurface {
 public:
  explicit FlowSurface(SurfaceGrid grid);  // validates
  SurfaceValue stress(double rate, double phi) const;
  SurfaceValue pressure(double rate, double phi) const;
  // Both at once (they share the spline weights).
  void evaluate(double rate, double phi, SurfaceValue& stress, SurfaceValue& pressure) const;
  const SurfaceGrid& grid() const { return grid_; }
  std::pair<double, double> phiRange() const { return {grid_.phi.front(), grid_.phi.back()}; }
  std::pair<double, double> rateRange() const { return {grid_.rate.front(), grid_.rate.back()}; }
  double regularization() const { return eps_; }  // 0: none (the grid starts at rate 0)

 private:
  SurfaceGrid grid_;
  CardinalSpline phiSpline_, rateSpline_;
  std::vector<double> stress_, pressure_;  // row-major m x n copies
  double eps_ = 0.0;
};

// Parametric bootstrap: a copy of the grid with every stress and pressure value replaced by
// value + SEM * N(0, 1), N drawn from a 64-bit Mersenne twister seeded with `seed`.
SurfaceGrid resampleSurface(const SurfaceGrid& grid, std::uint64_t seed);

}  // namespace rheoband::continuum
