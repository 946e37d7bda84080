// The phi x gdot surface and the two-field model against analytic surfaces written here as
// formulas, sampled onto the surface format, and answers computed independently of the code
// under test (bisection and Simpson in tests/continuum/reference.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <random>

#include "continuum/steady.hpp"
#include "continuum/surface.hpp"
#include "continuum/two_field.hpp"
#include "tests/continuum/reference.hpp"

namespace rheoband::continuum {
namespace {

using Formula = std::function<double(double g, double phi)>;
using testing::bisection;

SurfaceGrid sample(const Formula& sigma, const Formula& pressure, const std::vector<double>& phis,
                   const std::vector<double>& rates, double sem = 0.0) {
  SurfaceGrid s;
  s.phi = phis;
  s.rate = rates;
  for (double phi : phis) {
    std::vector<double> rs, rp;
    for (double g : rates) {
      rs.push_back(sigma(g, phi));
      rp.push_back(pressure(g, phi));
    }
    s.stressXy.push_back(rs);
    s.pressure.push_back(rp);
    s.stressXySem.push_back(std::vector<double>(rates.size(), sem));
    s.pressureSem.push_back(std::vector<double>(rates.size(), sem));
  }
  return s;
}

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v;
  for (int i = 0; i < n; ++i) v.push_back(a + (b - a) * i / (n - 1));
  return v;
}

// Sorted random points in (a, b) with both ends: an uneven grid.
std::vector<double> uneven(double a, double b, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(a, b);
  std::vector<double> v = {a, b};
  while (static_cast<int>(v.size()) < n) v.push_back(u(rng));
  std::sort(v.begin(), v.end());
  return v;
}

// sigma = 1 + s1 dphi + (1 + a1 dphi) [x^3 - d^2 x], x = g - 2, dphi = phi - 0.6 (cubic in g,
// linear in phi); P = p0 + pPhi dphi + pG x (linear). The constant-pressure density is linear
// in g, so Pi = p0 + pPhi (phi_bar - 0.6) + pG (Gamma - 2) exactly, for any profile.
struct LinearPressureSurface {
  double s1 = 2.0, a1 = 1.0, d = 1.0, p0 = 1.0, pPhi = 10.0, pG = 0.5;
  double sigma(double g, double phi) const {
    const double x = g - 2.0, dp = phi - 0.6;
    return 1.0 + s1 * dp + (1.0 + a1 * dp) * (x * x * x - d * d * x);
  }
  double pressure(double g, double phi) const { return p0 + pPhi * (phi - 0.6) + pG * (g - 2.0); }
  double exactPressure(double rate, double phiMean) const {
    return p0 + pPhi * (phiMean - 0.6) + pG * (rate - 2.0);
  }
  double phiAt(double g, double pi) const { return 0.6 + (pi - p0 - pG * (g - 2.0)) / pPhi; }
  double sigmaPi(double g, double pi) const { return sigma(g, phiAt(g, pi)); }
  double sigmaPiSlope(double g, double pi) const {
    const double x = g - 2.0, dp = phiAt(g, pi) - 0.6, ddp = -pG / pPhi;
    return s1 * ddp + a1 * ddp * (x * x * x - d * d * x) + (1.0 + a1 * dp) * (3.0 * x * x - d * d);
  }
  Formula sigmaFormula() const {
    return [*this](double g, double phi) { return sigma(g, phi); };
  }
  Formula pressureFormula() const {
    return [*this](double g, double phi) { return pressure(g, phi); };
  }
};

struct ExactSelection {
  double stress, pressure, rateLow, rateHigh, phiLow, phiHigh, fraction;
};

// Equal areas on sigma_Pi by bisection and Simpson (reference.hpp), extrema of sigma_Pi by
// bisection on its analytic slope.
ExactSelection exactSelection(const LinearPressureSurface& s, double rate, double phiMean) {
  ExactSelection e{};
  e.pressure = s.exactPressure(rate, phiMean);
  const double pi = e.pressure;
  auto sig = [&](double g) { return s.sigmaPi(g, pi); };
  auto slope = [&](double g) { return s.sigmaPiSlope(g, pi); };
  const double gMax = bisection(slope, 2.0 - 1.5 * s.d, 2.0);
  const double gMin = bisection(slope, 2.0, 2.0 + 1.5 * s.d);
  e.stress = testing::equalAreaStress(sig, [](double) { return 1.0; }, gMax - 3.0 * s.d, gMax,
                                      gMin, gMin + 3.0 * s.d, sig(gMin), sig(gMax));
  e.rateLow = bisection([&](double g) { return sig(g) - e.stress; }, gMax - 3.0 * s.d, gMax);
  e.rateHigh = bisection([&](double g) { return sig(g) - e.stress; }, gMin, gMin + 3.0 * s.d);
  e.phiLow = s.phiAt(e.rateLow, pi);
  e.phiHigh = s.phiAt(e.rateHigh, pi);
  e.fraction = (rate - e.rateLow) / (e.rateHigh - e.rateLow);
  return e;
}

std::shared_ptr<const FlowSurface> linearSurface(const LinearPressureSurface& s,
                                                 const std::vector<double>& phis,
                                                 const std::vector<double>& rates) {
  return std::make_shared<FlowSurface>(
      sample(s.sigmaFormula(), s.pressureFormula(), phis, rates));
}

TEST(Surface, ReproducesABicubicPolynomialOnAnUnevenGrid) {
  auto f = [](double g, double phi) {
    return 0.3 + 2.0 * g - g * g * g + phi * (1.0 - g * g) + 4.0 * phi * phi * phi * g;
  };
  auto fg = [](double g, double phi) { return 2.0 - 3.0 * g * g - 2.0 * phi * g + 4.0 * phi * phi * phi; };
  auto fp = [](double g, double phi) { return 1.0 - g * g + 12.0 * phi * phi * g; };
  const auto grid = sample(f, f, uneven(0.5, 0.8, 6, 3), uneven(0.2, 3.0, 9, 5));
  const FlowSurface s(grid);
  for (double g : {0.25, 0.7, 1.33, 2.9}) {
    for (double phi : {0.51, 0.6, 0.77}) {
      const SurfaceValue v = s.pressure(g, phi);
      EXPECT_NEAR(v.value, f(g, phi), 1e-12);
      EXPECT_NEAR(v.dRate, fg(g, phi), 1e-11);
      EXPECT_NEAR(v.dPhi, fp(g, phi), 1e-11);
    }
  }
}

TEST(Surface, ContinuesLinearlyOutsideTheGridAndTheStressVanishesAtRest) {
  auto f = [](double g, double phi) { return 1.0 + g * g + phi; };
  const auto grid = sample(f, f, linspace(0.5, 0.8, 4), linspace(1.0, 2.0, 5));
  const FlowSurface s(grid);
  // Below the lowest rate: value and slope at g = 1 continued (pressure: 2 + phi + 2 (g - 1)).
  EXPECT_NEAR(s.pressure(0.5, 0.6).value, 2.6 - 1.0, 1e-12);
  EXPECT_NEAR(s.pressure(0.5, 0.6).dRate, 2.0, 1e-12);
  EXPECT_NEAR(s.pressure(3.0, 0.9).value, 5.9 + 4.0, 1e-12);
  // The stress carries the factor 1 - exp(-g / eps), eps = 1e-2 of the lowest rate.
  EXPECT_EQ(s.regularization(), 1e-2);
  EXPECT_EQ(s.stress(0.0, 0.6).value, 0.0);
  const double g = 0.01;
  EXPECT_NEAR(s.stress(g, 0.6).value, (2.6 - 2.0 * 0.99) * (1.0 - std::exp(-1.0)), 1e-12);
}

TEST(Surface, BadGridsAreOneLineErrorsNamingTheField) {
  auto f = [](double g, double phi) { return g + phi; };
  auto grid = sample(f, f, {0.6, 0.7}, {1.0, 2.0, 3.0});
  grid.rate = {1.0, 3.0, 2.0};
  EXPECT_THROW(FlowSurface{grid}, std::invalid_argument);
  grid.rate = {1.0, 2.0, 3.0};
  grid.pressure[1].pop_back();
  try {
    FlowSurface s(grid);
    FAIL() << "a ragged pressure table was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pressure[1]"), std::string::npos) << e.what();
  }
}

TEST(ConstantPressure, SelectionIsEqualAreasOnSigmaPiWithExactPressure) {
  const LinearPressureSurface s;
  const auto surface = linearSurface(s, linspace(0.5, 0.8, 5), linspace(0.5, 3.5, 9));
  for (double rate : {1.6, 2.2, 2.6}) {
    for (double phiMean : {0.6, 0.62}) {
      const auto sel = selectConstantPressure(surface, rate, phiMean);
      const auto e = exactSelection(s, rate, phiMean);
      ASSERT_TRUE(sel.banded) << sel.message;
      EXPECT_NEAR(sel.pressure / e.pressure, 1.0, 1e-12);
      EXPECT_NEAR(sel.stress / e.stress, 1.0, 1e-9);
      EXPECT_NEAR(sel.phiLow, e.phiLow, 1e-9);
      EXPECT_NEAR(sel.phiHigh, e.phiHigh, 1e-9);
      EXPECT_NEAR(sel.fractionHigh, e.fraction, 1e-9);
      // The derivatives at the band states are those of the formula.
      EXPECT_NEAR(sel.fast.pressure.dPhi, s.pPhi, 1e-9);
      EXPECT_NEAR(sel.slow.pressure.dRate, s.pG, 1e-9);
      EXPECT_NEAR(sel.slow.stress.dPhi, s.s1 + s.a1 * (std::pow(e.rateLow - 2.0, 3) - (e.rateLow - 2.0)), 1e-9);
    }
  }
}

TwoFieldProblem problemOn(std::shared_ptr<const FlowSurface> surface, double rate, double phiMean,
                          double kappa, double height, double kappaPhi = 0.0) {
  TwoFieldProblem p;
  p.surface = std::move(surface);
  p.rate = rate;
  p.phiMean = phiMean;
  p.kappa = kappa;
  p.kappaPhi = kappaPhi;
  p.height = height;
  return p;
}

void expectExact(const TwoFieldResult& r, const ExactSelection& e) {
  ASSERT_TRUE(r.banded) << r.message;
  EXPECT_NEAR(r.selectedStress / e.stress, 1.0, 1e-6);
  EXPECT_NEAR(r.selectedPressure / e.pressure, 1.0, 1e-6);
  EXPECT_NEAR(r.phiLow, e.phiLow, 1e-5);
  EXPECT_NEAR(r.phiHigh, e.phiHigh, 1e-5);
  EXPECT_NEAR(r.rateLow, e.rateLow, 1e-5);
  EXPECT_NEAR(r.rateHigh, e.rateHigh, 1e-5);
  EXPECT_LT(r.stressSpread / e.stress, 1e-8);
  EXPECT_LT(r.pressureSpread / e.pressure, 1e-8);
}

TEST(TwoFieldSteady, LinearPressureSelectsEqualAreasOnSigmaPi) {
  const LinearPressureSurface s;
  const auto surface = linearSurface(s, linspace(0.5, 0.8, 5), linspace(0.5, 3.5, 9));
  for (double rate : {1.6, 2.2, 2.6}) {
    const double phiMean = 0.62;
    const auto r = solveTwoField(problemOn(surface, rate, phiMean, 1e-3, 10.0));
    const auto e = exactSelection(s, rate, phiMean);
    expectExact(r, e);
    // The interfaces carry O(w / L) of the rate: the fraction follows the lever rule closely.
    EXPECT_NEAR(r.fractionHigh, e.fraction, 2e-3);
    double mean = 0.0;
    for (double phi : r.phi) mean += phi / r.phi.size();
    EXPECT_NEAR(mean, phiMean, 1e-13);
  }
}

TEST(TwoFieldSteady, PhiIndependentStressReproducesTheOneFieldSolver) {
  // sigma = cubic in g only; P nonlinear in both (the density still redistributes).
  auto sigma = [](double g, double) {
    const double x = g - 2.0;
    return 1.0 + x * x * x - x;
  };
  auto pressure = [](double g, double phi) { return 0.5 + 8.0 * phi + 0.3 * g * g + 2.0 * phi * phi * g; };
  const auto surface = std::make_shared<FlowSurface>(
      sample(sigma, pressure, linspace(0.3, 0.9, 4), linspace(0.5, 3.5, 7)));
  TwoFieldOptions o2;
  o2.cells = 800;
  SteadyOptions o1;
  o1.cells = 800;
  for (double rate : {1.7, 2.4}) {
    const auto two = solveTwoField(problemOn(surface, rate, 0.65, 1e-3, 8.0), o2);
    SteadyProblem one;
    one.curve = std::make_shared<ConstantVolumeCurve>(surface, 0.65);
    one.gradient.kappa0 = 1e-3;
    one.height = 8.0;
    one.rate = rate;
    const auto ref = solveSteady(one, o1);
    ASSERT_TRUE(two.banded) << two.message;
    ASSERT_TRUE(ref.banded) << ref.message;
    EXPECT_NEAR(two.selectedStress, ref.selectedStress, 1e-10);
    ASSERT_EQ(two.halfRates.size(), ref.halfRates.size());
    double dist = 0.0;
    for (std::size_t k = 0; k < ref.halfRates.size(); ++k) {
      dist = std::max(dist, std::abs(two.halfRates[k] - ref.halfRates[k]));
    }
    EXPECT_LT(dist, 1e-8);
    EXPECT_NEAR(two.fractionHigh, ref.fractionHigh, 1e-8);
    // The density is the local one, P(g, phi) = Pi, cell by cell (kappa_phi = 0).
    for (std::size_t k = 0; k < two.halfRates.size(); k += 37) {
      EXPECT_NEAR(pressure(two.halfRates[k], two.halfPhi[k]), two.selectedPressure, 1e-9);
    }
  }
}

TEST(TwoFieldHardCases, CoarseAndUnevenSurfaceGridsStayExact) {
  const LinearPressureSurface s;
  // The fewest points a not-a-knot spline needs to reproduce the formula: 2 volume fractions
  // (linear in phi), 4 rates (cubic in g); and an uneven grid.
  for (const auto& [phis, rates] :
       {std::pair{std::vector<double>{0.5, 0.8}, std::vector<double>{0.5, 1.4, 2.9, 3.5}},
        std::pair{uneven(0.5, 0.8, 5, 11), uneven(0.5, 3.5, 13, 17)}}) {
    const auto r = solveTwoField(problemOn(linearSurface(s, phis, rates), 2.3, 0.63, 1e-3, 10.0));
    expectExact(r, exactSelection(s, 2.3, 0.63));
  }
}

TEST(TwoFieldHardCases, TinyAndLargeDensityContrast) {
  for (double pG : {1e-4, 1.0}) {
    LinearPressureSurface s;
    s.pG = pG;
    const auto surface = linearSurface(s, linspace(0.3, 1.0, 6), linspace(0.5, 3.5, 9));
    const auto r = solveTwoField(problemOn(surface, 2.2, 0.62, 1e-3, 10.0));
    const auto e = exactSelection(s, 2.2, 0.62);
    expectExact(r, e);
    // Contrast pG (g_high - g_low) / pPhi: 2e-5 and 0.2.
    EXPECT_NEAR(r.phiLow - r.phiHigh, pG * (e.rateHigh - e.rateLow) / s.pPhi, 1e-5);
  }
}

TEST(TwoFieldHardCases, SteepInterfaceWarnsAndRefinementRecoversTheAnswer) {
  const LinearPressureSurface s;
  const auto surface = linearSurface(s, linspace(0.5, 0.8, 5), linspace(0.5, 3.5, 9));
  const auto e = exactSelection(s, 2.2, 0.62);
  const auto p = problemOn(surface, 2.2, 0.62, 1e-5, 2.0);  // w ~ 5e-3, L / w ~ 400
  TwoFieldOptions coarse;
  coarse.cellsPerWidth = 2.5;
  const auto rc = solveTwoField(p, coarse);
  ASSERT_TRUE(rc.converged) << rc.message;
  ASSERT_FALSE(rc.warnings.empty());
  EXPECT_NE(rc.warnings.front().find("cells wide"), std::string::npos);
  TwoFieldOptions fine;
  fine.cellsPerWidth = 16.0;
  expectExact(solveTwoField(p, fine), e);
}

TEST(TwoFieldHardCases, WindowNearItsCriticalPoint) {
  // d -> 0 closes the window; at d = 0.05 the plateaus differ by 0.1 and the interface is wide.
  LinearPressureSurface s;
  s.d = 0.05;
  s.pG = 0.02;
  s.s1 = 0.05;
  const auto surface = linearSurface(s, linspace(0.5, 0.8, 5), linspace(1.5, 2.5, 9));
  const auto e = exactSelection(s, 2.0, 0.62);
  ASSERT_GT(e.rateHigh - e.rateLow, 0.05);
  const auto r = solveTwoField(problemOn(surface, 2.0, 0.62, 1e-7, 10.0));
  expectExact(r, e);
}

TEST(TwoFieldAdmissibility, NegativeCompressibilityIsReportedNotSolved) {
  LinearPressureSurface s;
  s.pPhi = -10.0;  // dP/dphi < 0 everywhere: the material would cavitate
  const auto surface = linearSurface(s, linspace(0.5, 0.8, 5), linspace(0.5, 3.5, 9));
  const auto sel = selectConstantPressure(surface, 2.2, 0.62);
  EXPECT_FALSE(sel.banded);
  EXPECT_FALSE(sel.admissible);
  EXPECT_NE(sel.inadmissible.find("dP/dphi"), std::string::npos) << sel.inadmissible;
  const auto r = solveTwoField(problemOn(surface, 2.2, 0.62, 1e-3, 10.0));
  EXPECT_FALSE(r.banded);
  ASSERT_TRUE(r.construction);
  EXPECT_FALSE(r.construction->admissible);
}

TEST(TwoFieldBootstrap, SpreadScalesWithTheSemAndVanishesWithout) {
  const LinearPressureSurface s;
  const auto phis = linspace(0.5, 0.8, 5);
  const auto rates = linspace(0.5, 3.5, 9);
  auto grid0 = sample(s.sigmaFormula(), s.pressureFormula(), phis, rates, 0.0);
  const auto exact = exactSelection(s, 2.2, 0.62);
  const auto b0 = bootstrapSelection(grid0, 2.2, 0.62, 4, 7);
  ASSERT_EQ(b0.banded, 4);
  EXPECT_NEAR(b0.pressure.mean, exact.pressure, 1e-12);
  EXPECT_EQ(b0.pressure.sd, 0.0);
  EXPECT_NEAR(b0.slow.dPressureDPhi.mean, s.pPhi, 1e-9);
  // Small noise: the answer is linear in the noise, so the spread doubles with the SEM
  // (same seeds, same normal deviates).
  const auto b1 = bootstrapSelection(sample(s.sigmaFormula(), s.pressureFormula(), phis, rates, 1e-7),
                                     2.2, 0.62, 16, 7);
  const auto b2 = bootstrapSelection(sample(s.sigmaFormula(), s.pressureFormula(), phis, rates, 2e-7),
                                     2.2, 0.62, 16, 7);
  ASSERT_GT(b1.stress.sd, 0.0);
  EXPECT_NEAR(b2.stress.sd / b1.stress.sd, 2.0, 1e-3);
  EXPECT_NEAR(b2.phiHigh.sd / b1.phiHigh.sd, 2.0, 1e-3);
}

TEST(TwoFieldTransient, DensityRedistributesAndReachesTheSteadyState) {
  LinearPressureSurface s;
  auto pressure = [](double g, double phi) { return 1.0 + 10.0 * (phi - 0.6) + 0.5 * (g - 2.0) + 0.2 * (g - 2.0) * (g - 2.0); };
  const auto surface = std::make_shared<FlowSurface>(
      sample(s.sigmaFormula(), pressure, linspace(0.5, 0.8, 5), linspace(0.5, 3.5, 9)));
  const int cells = 96;
  const auto p = problemOn(surface, 2.2, 0.62, 2e-3, 2.0, 4e-4);
  TwoFieldOptions o;
  o.cells = cells;
  const auto steady = solveTwoField(p, o);
  ASSERT_TRUE(steady.banded) << steady.message;
  // Start: the rate bands of the selection (a tanh pair centred at L / 2), uniform density.
  const auto& sel = *steady.construction;
  const double h = p.height / cells, a = 0.5 * sel.fractionHigh * p.height, w = 0.1;
  std::vector<double> g0(cells), phi0(cells, p.phiMean);
  for (int i = 0; i < cells; ++i) {
    const double y = (i + 0.5) * h - 0.5 * p.height;
    g0[i] = sel.rateLow + 0.5 * (sel.rateHigh - sel.rateLow) *
                              (std::tanh((y + a) / w) - std::tanh((y - a) / w));
  }
  TwoFieldTransientOptions to;
  to.density = 1.0;
  to.mobility = 1.0;
  to.endTime = 2e3;
  // CVODE at rtol 1e-9; the run stops once both spreads are below 1e-9 of their scales.
  to.steadyTolerance = 1e-9;
  to.relativeTolerance = 1e-9;
  to.absoluteTolerance = 1e-11;
  const auto tr = integrateTwoField(p, g0, phi0, to);
  ASSERT_TRUE(tr.reachedSteady) << tr.message;
  EXPECT_EQ(tr.phiContrast.front(), 0.0);
  EXPECT_NEAR(tr.phiContrast.back(), steady.phiLow - steady.phiHigh, 1e-6);
  for (double m : tr.meanPhi) EXPECT_NEAR(m, p.phiMean, 1e-13);
  for (double m : tr.meanRate) EXPECT_NEAR(m, p.rate, 1e-12);
  EXPECT_NEAR(tr.stress.back() / steady.selectedStress, 1.0, 1e-7);
  EXPECT_NEAR(tr.pressure.back() / steady.selectedPressure, 1.0, 1e-7);
  ASSERT_EQ(tr.g.size(), steady.g.size());
  double dg = 0.0, dphi = 0.0;
  for (int i = 0; i < cells; ++i) {
    dg = std::max(dg, std::abs(tr.g[i] - steady.g[i]));
    dphi = std::max(dphi, std::abs(tr.phi[i] - steady.phi[i]));
  }
  EXPECT_LT(dg, 1e-6);
  EXPECT_LT(dphi, 1e-6);
}

}  // namespace
}  // namespace rheoband::continuum
