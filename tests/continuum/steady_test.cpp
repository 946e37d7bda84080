// Steady banded states against closed forms (docs/continuum.md, "Derivations") and independent
// constructions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "continuum/periodic.hpp"
#include "continuum/steady.hpp"
#include "tests/continuum/reference.hpp"
#include "tests/continuum/problems.hpp"

namespace rheoband::continuum {
namespace {

using testing::cubicProblem;

double tanhWidth(double kappa) { return std::sqrt(2.0 * kappa); }

TEST(SteadyCubic, SelectedStressIsSigmaStarForThreeFractions) {
  const double kappa = 1e-2;
  const double height = 70.0 * tanhWidth(kappa);  // L / w = 70
  for (double f : {0.3, 0.5, 0.7}) {
    const auto r = solveSteady(cubicProblem(kappa, height, 1.0 + 2.0 * f));
    ASSERT_TRUE(r.banded) << r.message;
    EXPECT_NEAR(r.selectedStress, 1.0, 1e-10) << "f = " << f;
    EXPECT_LT(r.stressSpread, 1e-10);
    // Plateaus g_m -/+ delta, up to the tail 2 delta exp(-2 d / w) at the nearer wall (d >= 10 w).
    EXPECT_NEAR(r.rateLow, 1.0, 1e-8);
    EXPECT_NEAR(r.rateHigh, 3.0, 1e-8);
    // Lever rule for the interface positions (exact for the symmetric cubic up to the tails).
    EXPECT_NEAR(r.fractionHigh, f, 1e-8);
    ASSERT_EQ(r.interfaces.size(), 2u);
    EXPECT_NEAR(r.interfaces[1] - r.interfaces[0], f * height, 1e-7);
    // Interface width within 1 % (both the integral rule and the maximum slope).
    EXPECT_NEAR(r.interfaceWidth / tanhWidth(kappa), 1.0, 0.01);
    EXPECT_NEAR(r.slopeWidth / tanhWidth(kappa), 1.0, 0.01);
  }
}

// Max error against the tanh (kink) profile at f = 1/2, L / w = 80 (mirror tails ~ 1e-17).
double tanhProfileError(int cells) {
  const double kappa = 1e-2, w = tanhWidth(kappa), height = 80.0 * w;
  SteadyOptions o;
  o.cells = cells;
  const auto r = solveSteady(cubicProblem(kappa, height, 2.0), o);
  EXPECT_TRUE(r.banded) << r.message;
  const double h = height / cells;
  const double y0 = 0.25 * height;  // interface of the half period, fast band at y = 0
  double err = 0.0;
  for (std::size_t k = 0; k < r.halfRates.size(); ++k) {
    const double y = (k + 0.5) * h;
    err = std::max(err, std::abs(r.halfRates[k] - (2.0 + std::tanh((y0 - y) / w))));
  }
  return err;
}

TEST(SteadyCubic, ProfileConvergesAtFourthOrder) {
  // h / w = 0.2, 0.1, 0.05: inside the asymptotic range, well above round-off.
  const double e1 = tanhProfileError(400);
  const double e2 = tanhProfileError(800);
  const double e3 = tanhProfileError(1600);
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.1) << e1 << " " << e2;
  EXPECT_NEAR(std::log2(e2 / e3), 4.0, 0.1) << e2 << " " << e3;
}

// The interface-clustered grid (SteadyOptions::clustering) keeps the design order and the answers.
double mappedTanhError(int cells, double f, SteadyResult* out = nullptr) {
  const double kappa = 1e-2, w = tanhWidth(kappa), height = 70.0 * w;
  SteadyOptions o;
  o.cells = cells;
  o.clustering = 10.0;
  o.clusterWidth = 2.0;
  const auto r = solveSteady(cubicProblem(kappa, height, 1.0 + 2.0 * f), o);
  EXPECT_TRUE(r.banded) << r.message;
  const double y0 = 0.5 * f * height;
  double err = 0.0;
  for (std::size_t k = 0; k < r.halfRates.size(); ++k) {
    err = std::max(err, std::abs(r.halfRates[k] - (2.0 + std::tanh((y0 - r.halfY[k]) / w))));
  }
  if (out) *out = r;
  return err;
}

TEST(SteadyCubic, ClusteredGridConvergesAtFourthOrder) {
  const double e1 = mappedTanhError(200, 0.5);
  const double e2 = mappedTanhError(400, 0.5);
  const double e3 = mappedTanhError(800, 0.5);
  EXPECT_NEAR(std::log2(e1 / e2), 4.0, 0.1) << e1 << " " << e2;
  EXPECT_NEAR(std::log2(e2 / e3), 4.0, 0.1) << e2 << " " << e3;
  for (double f : {0.3, 0.7}) {
    SteadyResult r;
    EXPECT_LT(mappedTanhError(800, f, &r), 1e-7);
    EXPECT_NEAR(r.selectedStress, 1.0, 1e-10);
    EXPECT_NEAR(r.fractionHigh, f, 1e-8);
    EXPECT_NEAR(r.interfaceWidth / tanhWidth(1e-2), 1.0, 0.01);
  }
}

// Finite box at f = 1/2: g = g_m + A sn(lambda (L/4 - y) | m) on the half period, with
// 4 K(m) sqrt(1 + m) = sqrt(2) L / w, A^2 = 2 m delta^2 / (1 + m), lambda^2 = a delta^2/(kappa (1+m)).
TEST(SteadyCubic, FiniteBoxMatchesEllipticSolution) {
  const double kappa = 1e-2, w = tanhWidth(kappa), height = 6.0 * w;
  const double m = testing::bisection(
      [&](double mm) {
        return 4.0 * std::comp_ellint_1(std::sqrt(mm)) * std::sqrt(1.0 + mm) -
               std::sqrt(2.0) * height / w;
      },
      1e-12, 1.0 - 1e-12);
  const double amp = std::sqrt(2.0 * m / (1.0 + m));
  const double lambda = std::sqrt(1.0 / (kappa * (1.0 + m)));
  SteadyOptions o;
  o.cells = 400;
  const auto r = solveSteady(cubicProblem(kappa, height, 2.0), o);
  ASSERT_TRUE(r.banded) << r.message;
  EXPECT_NEAR(r.selectedStress, 1.0, 1e-12);
  const double h = height / o.cells;
  double err = 0.0;
  for (std::size_t k = 0; k < r.halfRates.size(); ++k) {
    const double y = (k + 0.5) * h;
    err = std::max(err, std::abs(r.halfRates[k] -
                                 (2.0 + amp * testing::jacobiSn(lambda * (0.25 * height - y), m))));
  }
  EXPECT_LT(err, 1e-8);
  EXPECT_LT(amp, 0.99);  // the box visibly shrinks the band amplitude below delta
  EXPECT_NEAR(r.rateHigh - 2.0, amp, 1e-8);
}

TEST(SteadyCubic, NoBandingBelowTheLinearThreshold) {
  const double kappa = 1e-2, w = tanhWidth(kappa);
  const double threshold = std::sqrt(2.0) * std::numbers::pi * w;
  SteadyOptions o;
  o.cells = 200;
  const auto below = solveSteady(cubicProblem(kappa, 0.97 * threshold, 2.0), o);
  EXPECT_FALSE(below.banded);
  EXPECT_TRUE(below.converged) << below.message;
  EXPECT_NEAR(below.selectedStress, 1.0, 1e-12);
  const auto above = solveSteady(cubicProblem(kappa, 1.1 * threshold, 2.0), o);
  EXPECT_TRUE(above.banded) << above.message;
}

// sigma = 0.1 g + 2 g exp(-g): the non-symmetric test curve of docs/continuum.md.
SteadyProblem bumpProblem(KappaForm form, double kappaSlope) {
  SteadyProblem p;
  p.curve = std::make_shared<BumpCurve>(0.1, 2.0, 1.0);
  p.gradient.kappa0 = 2e-3;
  p.gradient.form = form;
  p.gradient.kappaSlope = kappaSlope;
  p.height = 20.0;
  p.rate = 3.0;
  return p;
}

double referenceStress(const SteadyProblem& p) {
  auto sigma = [](double g) { return 0.1 * g + 2.0 * g * std::exp(-g); };
  const Gradient grad = p.gradient;
  auto weight = [&](double g) {
    const double k = grad.kappa0 * (1.0 + grad.kappaSlope * g);
    if (grad.form == KappaForm::kDhont) return 1.0 / k;
    if (grad.form == KappaForm::kDivergence) return k;
    return 1.0;
  };
  // Local maximum near 1.16, minimum near 4.14: brackets [0, 1.16] and [4.14, 12]; the stress
  // lies between sigma(4.14) and sigma(1.16).
  return testing::equalAreaStress(sigma, weight, 0.0, 1.16, 4.14, 12.0, sigma(4.14) + 1e-9,
                                  sigma(1.16) - 1e-9);
}

TEST(SteadyBump, SelectedStressIsTheEqualAreaRoot) {
  const auto p = bumpProblem(KappaForm::kConstant, 0.0);
  SteadyOptions o;
  o.cells = 4000;
  const auto r = solveSteady(p, o);
  ASSERT_TRUE(r.banded) << r.message;
  EXPECT_NEAR(r.selectedStress, referenceStress(p), 1e-6);
  EXPECT_NEAR(r.selectedStress, 0.64908943, 1e-7);  // from code independent of rheoband
}

TEST(SteadyBump, EachKappaFormFollowsItsOwnRule) {
  SteadyOptions o;
  o.cells = 4000;
  for (auto form : {KappaForm::kDhont, KappaForm::kDivergence}) {
    const auto p = bumpProblem(form, 1.0);
    const auto r = solveSteady(p, o);
    ASSERT_TRUE(r.banded) << r.message;
    EXPECT_NEAR(r.selectedStress, referenceStress(p), 1e-6) << kappaFormName(form);
  }
  // The rules differ visibly: a solver with the wrong form fails the assertion above.
  EXPECT_GT(std::abs(referenceStress(bumpProblem(KappaForm::kDhont, 1.0)) -
                     referenceStress(bumpProblem(KappaForm::kDivergence, 1.0))),
            0.05);
}

TEST(SteadyInput, MonotonicCurveIsNoBandingNotAnError) {
  SteadyProblem p;
  p.curve = std::make_shared<BagnoldCurve>(1.0, 0.5);
  p.gradient.kappa0 = 1e-2;
  p.height = 10.0;
  p.rate = 2.0;
  const auto r = solveSteady(p);
  EXPECT_FALSE(r.banded);
  EXPECT_NE(r.message.find("no banding"), std::string::npos);
  EXPECT_DOUBLE_EQ(r.selectedStress, 2.0 + 0.5 * 4.0);
}

void expectOneLineError(const SteadyProblem& p, const std::string& key) {
  try {
    solveSteady(p);
    ADD_FAILURE() << "no error for " << key;
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(key), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(SteadyInput, BadInputIsAOneLineError) {
  auto p = cubicProblem(1e-2, 10.0, 2.0);
  p.gradient.kappa0 = 0.0;
  expectOneLineError(p, "continuum.kappa");
  p = cubicProblem(-1e-2, 10.0, 2.0);
  expectOneLineError(p, "continuum.kappa");
  p = cubicProblem(1e-2, 0.0, 2.0);
  expectOneLineError(p, "continuum.height");
  p = cubicProblem(1e-2, -3.0, 2.0);
  expectOneLineError(p, "continuum.height");
  p = cubicProblem(1e-2, 10.0, 2.0);
  p.curve = std::make_shared<RangedCurve>(p.curve, 1.5, 2.5);  // a fit over rates [1.5, 2.5]
  p.rate = 3.0;
  expectOneLineError(p, "continuum.rate");
}

}  // namespace
}  // namespace rheoband::continuum


namespace rheoband::continuum {
namespace {

// The full-periodic Newton path (KINSOL + KLU; mean and Fourier phase conditions, drift
// unknown) agrees with the reflection-reduced solver on the non-symmetric curve, from a crude
// tanh-pair guess: same stress, zero drift, the same profile cell by cell.
TEST(SteadyPeriodic, FullPeriodicNewtonAgreesWithTheReducedSolver) {
  SteadyProblem p;
  p.curve = std::make_shared<BumpCurve>(0.1, 2.0, 1.0);
  p.gradient.kappa0 = 2e-3;
  p.height = 10.0;
  p.rate = 3.0;
  SteadyOptions so;
  so.cells = 1000;
  const auto reduced = solveSteady(p, so);
  ASSERT_TRUE(reduced.banded) << reduced.message;
  std::vector<double> g0(so.cells);
  double mean = 0.0;
  for (int i = 0; i < so.cells; ++i) {
    const double y = (i + 0.5) * p.height / so.cells;
    g0[i] = 0.5 + 5.5 * 0.5 * (std::tanh((y - 3.0) / 0.3) - std::tanh((y - 7.0) / 0.3));
    mean += g0[i] / so.cells;
  }
  for (double& v : g0) v += p.rate - mean;
  // The reduced profile has its fast band centred at L/2.
  const auto full = solvePeriodic(p, g0, 0.5 * p.height);
  ASSERT_TRUE(full.converged) << full.residual << " flag " << full.flag;
  EXPECT_NEAR(full.selectedStress, reduced.selectedStress, 1e-10);
  EXPECT_NEAR(full.drift, 0.0, 1e-12);
  ASSERT_EQ(full.g.size(), reduced.g.size());
  double diff = 0.0;
  for (std::size_t i = 0; i < full.g.size(); ++i) diff = std::max(diff, std::abs(full.g[i] - reduced.g[i]));
  EXPECT_LT(diff, 1e-8);
}

}  // namespace
}  // namespace rheoband::continuum

namespace rheoband::continuum {
namespace {

// Invariances of the width (docs/continuum.md, "Derivations"): kappa g'' = sigma - Sigma is
// invariant under y -> y / sqrt(kappa), so with L and h scaled by sqrt(kappa) the discrete problem
// is the same one: w / sqrt(kappa) is equal to round-off. And w does not depend on Gamma (the
// interfaces only move) up to the exponentially small interaction of the interfaces (measured 2e-8
// here).
TEST(SteadyBump, WidthScalesAsSqrtKappaAndIgnoresTheRate) {
  auto solve = [](double kappa, double height, double rate) {
    SteadyProblem p;
    p.curve = std::make_shared<BumpCurve>(0.1, 2.0, 1.0);
    p.gradient.kappa0 = kappa;
    p.height = height;
    p.rate = rate;
    SteadyOptions o;
    o.cells = 2000;
    const auto r = solveSteady(p, o);
    EXPECT_TRUE(r.banded) << r.message;
    return r;
  };
  const auto a = solve(2e-3, 10.0, 3.0);
  const auto b = solve(8e-3, 20.0, 3.0);
  EXPECT_NEAR(b.interfaceWidth / a.interfaceWidth, 2.0, 1e-9);
  EXPECT_NEAR(b.selectedStress, a.selectedStress, 1e-11);
  // Bands at least 4 wide (> 25 decay lengths) on both sides of each interface.
  const auto c = solve(2e-3, 20.0, 2.4);
  const auto d = solve(2e-3, 20.0, 3.6);
  const auto e = solve(2e-3, 20.0, 3.0);
  EXPECT_NEAR(c.interfaceWidth / e.interfaceWidth, 1.0, 1e-6);
  EXPECT_NEAR(d.interfaceWidth / e.interfaceWidth, 1.0, 1e-6);
}

}  // namespace
}  // namespace rheoband::continuum
