// Transient solvers: Lyapunov functional, conservation, exact discrete linear growth rates,
// reproducible seeding, metastability, the front velocity under an imposed stress, and the
// full-periodic (KLU) relaxation agreeing with the reduced steady solver.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <limits>
#include <numbers>

#include "continuum/steady.hpp"
#include "continuum/transient.hpp"
#include "tests/continuum/problems.hpp"

namespace rheoband::continuum {
namespace {

constexpr double kPi = std::numbers::pi;

using testing::cubicProblem;

// Discrete energy of the fourth-order scheme: h sum W(g_i) - (kappa h / 2) g . D2 g with
// W' = sigma (cubic: W = g + (x^4/4 - x^2/2), x = g - 2); s_i = dE/dg_i / h exactly.
struct Energy {
  double value;
  double roundOff;  // (n + 2) eps sum |terms|: the floating-point error bound of the sum
};
Energy energy(const std::vector<double>& g, double kappa, double height) {
  const int n = static_cast<int>(g.size());
  const double h = height / n;
  auto at = [&](int k) { return g[((k % n) + n) % n]; };
  double e = 0.0, abs = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = g[i] - 2.0;
    const double d2 = (-at(i - 2) + 16 * at(i - 1) - 30 * at(i) + 16 * at(i + 1) - at(i + 2)) /
                      (12.0 * h * h);
    const double term = h * (g[i] + 0.25 * x * x * x * x - 0.5 * x * x) - 0.5 * kappa * h * g[i] * d2;
    e += term;
    abs += std::abs(h * g[i]) + std::abs(h * 0.25 * x * x * x * x) + std::abs(h * 0.5 * x * x) +
           std::abs(0.5 * kappa * h * g[i]) * 64.0 / (12.0 * h * h) * std::abs(g[i]);
  }
  return {e, (n + 2) * std::numeric_limits<double>::epsilon() * abs};
}

TEST(Relaxation, LyapunovDecreasesAndMeanIsConserved) {
  const double kappa = 1e-2, height = 10.0;
  const int n = 400;
  auto g0 = seededPerturbation(n, 7);
  for (double& v : g0) v = 2.0 + 0.05 * v;
  TransientOptions o;
  o.endTime = 200.0;
  const auto r = relaxConstrained(cubicProblem(kappa, height, 2.0), g0, o);
  ASSERT_TRUE(r.message.empty()) << r.message;
  ASSERT_GE(r.snapshots.size(), 50u);
  Energy previous = energy(r.snapshots.front(), kappa, height);
  int strictDecreases = 0;
  for (std::size_t k = 1; k < r.snapshots.size(); ++k) {
    const Energy e = energy(r.snapshots[k], kappa, height);
    // Non-increasing up to the round-off of evaluating the two sums.
    EXPECT_LE(e.value, previous.value + e.roundOff + previous.roundOff)
        << "t = " << r.times[k] << " increase " << e.value - previous.value;
    if (e.value < previous.value - e.roundOff - previous.roundOff) ++strictDecreases;
    previous = e;
  }
  EXPECT_GT(strictDecreases, 20);  // and it really decreases while the bands form
  for (double m : r.meanRate) EXPECT_NEAR(m, 2.0, 1e-9);
  // One band pair at the plateau stress.
  EXPECT_NEAR(r.stress.back(), 1.0, 1e-6);
  EXPECT_EQ(crossings(r.g, height, 2.0).size(), 2u);
}

// The discrete symbols of the fourth-order second difference and of the momentum form.
double d2Symbol(double k, double h) {
  return (-2.0 * std::cos(2.0 * k * h) + 32.0 * std::cos(k * h) - 30.0) / (12.0 * h * h);
}

double modeAmplitude(const std::vector<double>& g, double mean, int mode) {
  const int n = static_cast<int>(g.size());
  double a = 0.0;
  for (int i = 0; i < n; ++i) a += (g[i] - mean) * std::cos(2.0 * kPi * mode * (i + 0.5) / n);
  return 2.0 * a / n;
}

TEST(Relaxation, LinearGrowthRateIsTheDiscreteDispersionRelation) {
  const double kappa = 1e-2, height = 10.0, tau = 1.0, rate = 2.1;
  const int n = 200, mode = 3;
  const double h = height / n, k = 2.0 * kPi * mode / height, eps = 1e-4;
  std::vector<double> g0(n);
  for (int i = 0; i < n; ++i) g0[i] = rate + eps * std::cos(k * (i + 0.5) * h);
  const auto p = cubicProblem(kappa, height, rate);
  TransientOptions o;
  o.endTime = 2.0;
  o.outputTimes = {2.0};
  o.relativeTolerance = 1e-11;
  o.absoluteTolerance = 1e-16;
  const auto r = relaxConstrained(p, g0, o);
  ASSERT_EQ(r.snapshots.size(), 2u) << r.message;
  const double growth = std::log(modeAmplitude(r.snapshots[1], rate, mode) / eps) / 2.0;
  const double exact = -(p.curve->slope(rate) - kappa * d2Symbol(k, h)) / tau;
  EXPECT_GT(exact, 0.0);  // inside the spinodal: the mode grows
  EXPECT_NEAR(growth, exact, 1e-5 * std::abs(exact));
}

TEST(Momentum, LinearGrowthRateAndExactMeanRate) {
  const double kappa = 1e-2, height = 10.0, rho = 1.0, rate = 2.1;
  const int n = 200, mode = 3;
  const double h = height / n, k = 2.0 * kPi * mode / height, eps = 1e-6;
  std::vector<double> g0(n);
  for (int i = 0; i < n; ++i) g0[i] = rate + eps * std::cos(k * (i + 0.5) * h);
  const auto p = cubicProblem(kappa, height, rate);
  TransientOptions o;
  o.timeScale = rho;
  o.endTime = 1.0;  // linear regime: the mode grows by e^3.3
  o.outputTimes = {1.0};
  o.relativeTolerance = 1e-11;
  o.absoluteTolerance = 1e-16;
  const auto r = integrateMomentum(p, g0, o);
  ASSERT_EQ(r.snapshots.size(), 2u) << r.message;
  // rho dg/dt = Delta_h s with the symbol of the two first differences, -4 sin^2(kh/2) / h^2.
  const double exact = -(4.0 * std::pow(std::sin(0.5 * k * h), 2) / (h * h)) *
                       (p.curve->slope(rate) - kappa * d2Symbol(k, h)) / rho;
  ASSERT_GT(exact, 0.0);
  const double growth = std::log(modeAmplitude(r.snapshots[1], rate, mode) / eps) / 1.0;
  EXPECT_NEAR(growth, exact, 1e-5 * std::abs(exact));
  for (double m : r.meanRate) EXPECT_NEAR(m, rate, 1e-12);
}

TEST(Momentum, SpinodalStartBandsWithExactMean) {
  const double kappa = 1e-2, height = 10.0;
  const int n = 400;
  auto g0 = seededPerturbation(n, 3);
  for (double& v : g0) v = 2.0 + 1e-2 * v;
  TransientOptions o;
  o.endTime = 60.0;
  o.keepSnapshots = false;
  const auto r = integrateMomentum(cubicProblem(kappa, height, 2.0), g0, o);
  ASSERT_TRUE(r.message.empty()) << r.message;
  const auto [mn, mx] = std::minmax_element(r.g.begin(), r.g.end());
  EXPECT_GT(*mx - *mn, 1.9);  // plateaus near 1 and 3
  for (double m : r.meanRate) EXPECT_NEAR(m, 2.0, 1e-12);
}

TEST(Relaxation, HomogeneousStartStaysHomogeneousAndSeedsAreReproducible) {
  const double kappa = 1e-2, height = 10.0;
  const int n = 200;
  TransientOptions o;
  o.endTime = 50.0;
  o.keepSnapshots = false;
  const auto p = cubicProblem(kappa, height, 2.0);
  const auto flat = relaxConstrained(p, std::vector<double>(n, 2.0), o);
  for (double v : flat.g) EXPECT_EQ(v, 2.0);  // a steady state: nothing may happen
  auto seeded = [&](std::uint64_t seed) {
    auto g0 = seededPerturbation(n, seed);
    for (double& v : g0) v = 2.0 + 1e-4 * v;
    return crossings(relaxConstrained(p, g0, o).g, height, 2.0);
  };
  const auto a = seeded(11), b = seeded(11), c = seeded(12);
  ASSERT_GE(a.size(), 2u);  // banded (one or more pairs)
  EXPECT_EQ(a, b);          // bit-identical band positions for the same seed
  ASSERT_GE(c.size(), 2u);
  EXPECT_NE(a, c);
}

TEST(Relaxation, MetastableWindowNeedsALargeEnoughNucleus) {
  // Gamma = 2.8 lies between the spinodal 2 + 1/sqrt(3) and the binodal 3: linearly stable.
  const double kappa = 1e-2, height = 10.0, rate = 2.8;
  const int n = 400;
  const auto p = cubicProblem(kappa, height, rate);
  TransientOptions o;
  o.endTime = 400.0;
  o.keepSnapshots = false;
  auto small = seededPerturbation(n, 5);
  for (double& v : small) v = rate + 1e-2 * v;
  const auto rs = relaxConstrained(p, small, o);
  const auto [smn, smx] = std::minmax_element(rs.g.begin(), rs.g.end());
  EXPECT_LT(*smx - *smn, 1e-6);  // decayed back to homogeneous flow
  // A slow nucleus: a Gaussian dip down to the low plateau over a few widths, mean restored.
  std::vector<double> big(n);
  double mean = 0.0;
  for (int i = 0; i < n; ++i) {
    const double y = (i + 0.5) * height / n - 0.5 * height;
    big[i] = rate - 1.8 * std::exp(-y * y / (2.0 * 0.4 * 0.4));
    mean += big[i] / n;
  }
  for (double& v : big) v += rate - mean;
  o.endTime = 1e4;
  o.steadyTolerance = 1e-10;
  const auto rb = relaxConstrained(p, big, o);
  ASSERT_TRUE(rb.reachedSteady) << rb.message;
  const auto [bmn, bmx] = std::minmax_element(rb.g.begin(), rb.g.end());
  EXPECT_GT(*bmx - *bmn, 1.9);
  // The banded state it reaches is the steady solver's (the thin low band, 10 % of L, shifts the
  // stress by ~1e-5 from Sigma* = 1; the same grid gives the same shift).
  SteadyOptions so;
  so.cells = n;
  const auto steady = solveSteady(p, so);
  ASSERT_TRUE(steady.banded) << steady.message;
  EXPECT_NEAR(rb.stress.back(), steady.selectedStress, 1e-9);
}

TEST(Relaxation, FullPeriodicKluPathAgreesWithTheReducedSolver) {
  // Non-symmetric curve: the relaxed full-period state and the reduced Newton solve share the
  // fourth-order cell stresses, so they must agree to the solver tolerances.
  SteadyProblem p;
  p.curve = std::make_shared<BumpCurve>(0.1, 2.0, 1.0);
  p.gradient.kappa0 = 2e-3;
  p.height = 10.0;
  p.rate = 3.0;
  SteadyOptions so;
  so.cells = 800;
  const auto steady = solveSteady(p, so);
  ASSERT_TRUE(steady.banded) << steady.message;
  // Start from a crude tanh pair, not the answer.
  std::vector<double> g0(so.cells);
  for (int i = 0; i < so.cells; ++i) {
    const double y = (i + 0.5) * p.height / so.cells;
    g0[i] = 0.5 + 5.5 * 0.5 * (std::tanh((y - 3.0) / 0.3) - std::tanh((y - 7.0) / 0.3));
  }
  double mean = 0.0;
  for (double v : g0) mean += v / so.cells;
  for (double& v : g0) v += p.rate - mean;
  TransientOptions o;
  o.endTime = 1e4;
  o.steadyTolerance = 1e-9;
  o.relativeTolerance = 1e-10;
  o.absoluteTolerance = 1e-12;
  o.keepSnapshots = false;
  const auto r = relaxConstrained(p, g0, o);
  ASSERT_TRUE(r.reachedSteady) << r.message << " residual " << r.residual.back();
  EXPECT_NEAR(r.stress.back(), steady.selectedStress, 1e-8);
  const auto [mn, mx] = std::minmax_element(r.g.begin(), r.g.end());
  EXPECT_NEAR(*mn, steady.rateLow, 1e-6);
  EXPECT_NEAR(*mx, steady.rateHigh, 1e-6);
}

TEST(Front, VelocityChangesSignAtTheSelectedStress) {
  const auto p = cubicProblem(1e-2, 10.0, 2.0);
  SteadyOptions grid;
  grid.cells = 400;
  const double up = frontVelocity(p, 1.02, 5.0, grid);
  const double down = frontVelocity(p, 0.98, 5.0, grid);
  const double at = frontVelocity(p, 1.0, 5.0, grid);
  EXPECT_GT(up, 0.0);   // a higher stress favours the fast band
  EXPECT_LT(down, 0.0);
  EXPECT_LT(std::abs(at), 1e-6 * up);
  // Non-symmetric curve: the sign flips across its own equal-area stress.
  SteadyProblem b;
  b.curve = std::make_shared<BumpCurve>(0.1, 2.0, 1.0);
  b.gradient.kappa0 = 2e-3;
  b.height = 10.0;
  b.rate = 3.0;
  grid.cells = 800;
  const double sel = solveSteady(b, grid).selectedStress;
  EXPECT_GT(frontVelocity(b, sel + 0.01, 5.0, grid), 0.0);
  EXPECT_LT(frontVelocity(b, sel - 0.01, 5.0, grid), 0.0);
}

}  // namespace
}  // namespace rheoband::continuum
