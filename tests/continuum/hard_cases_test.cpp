// Hard cases of the steady solver: a regularized yield stress, an under-resolved
// interface, rates near the binodal, a very deep minimum.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "continuum/steady.hpp"
#include "tests/continuum/reference.hpp"

namespace rheoband::continuum {
namespace {

// sigma = (1 + sqrt(g) + exp(-g / 0.1)) (1 - exp(-g / eps)): a solid band at g -> 0 (static
// yield stress 2) coexisting with a flowing one. As eps -> 0 the low branch becomes the segment
// g = 0, stress in [0, 2], whose area in g vanishes: the limit stress solves
// integral_0^{g_high} (core - S) dg = 0 and the solid band has rate 0.
TEST(HardCases, YieldStressConvergesAsTheRegularizationVanishes) {
  auto core = [](double g) { return 1.0 + std::sqrt(g) + std::exp(-g / 0.1); };
  auto highRoot = [&](double s) {
    return testing::bisection([&](double g) { return core(g) - s; }, 0.225, 10.0);
  };
  const double s0 = testing::bisection(
      [&](double s) {
        return testing::simpson([&](double g) { return core(g) - s; }, 0.0, highRoot(s), 20000);
      },
      1.6, 1.75);
  const double rate = 0.3;
  const double f0 = rate / highRoot(s0);
  double previousError = 0.0, previousFractionError = 0.0;
  for (double eps : {4e-3, 2e-3, 1e-3}) {
    SteadyProblem p;
    p.curve = std::make_shared<HerschelBulkleyCurve>(1.0, 1.0, 0.5, eps, 1.0, 0.1);
    p.gradient.kappa0 = 1e-3;
    p.height = 2.0;
    p.rate = rate;
    const auto r = solveSteady(p);
    ASSERT_TRUE(r.banded) << "eps = " << eps << ": " << r.message;
    const double error = std::abs(r.selectedStress - s0);
    const double fractionError = std::abs(r.fractionHigh - f0);
    EXPECT_LT(r.rateLow, 10.0 * eps);  // the solid band
    if (previousError > 0.0) {
      // First order in eps: the error halves with eps (observed order 1 within 0.1).
      EXPECT_NEAR(std::log2(previousError / error), 1.0, 0.1) << "eps = " << eps;
      EXPECT_LT(fractionError, previousFractionError);
    }
    previousError = error;
    previousFractionError = fractionError;
  }
  EXPECT_LT(previousError, 3e-3);
}

TEST(HardCases, ThinInterfaceWarnsAndRefinementGivesTheAnswer) {
  SteadyProblem p;
  p.curve = std::make_shared<CubicCurve>(1.0, 1.0, 1.0, 2.0);
  p.gradient.kappa0 = 1e-2;  // w = 0.1414
  p.height = 10.0;
  p.rate = 2.4;
  SteadyOptions coarse;
  coarse.cells = 142;  // w / h = 2
  const auto c = solveSteady(p, coarse);
  ASSERT_FALSE(c.warnings.empty());
  EXPECT_NE(c.warnings.front().find("cells wide"), std::string::npos);
  SteadyOptions fine;
  fine.cells = 1420;  // w / h = 20
  const auto f = solveSteady(p, fine);
  ASSERT_TRUE(f.banded) << f.message;
  EXPECT_TRUE(f.warnings.empty());
  EXPECT_NEAR(f.selectedStress, 1.0, 1e-10);
}

TEST(HardCases, RatesTowardsTheBinodalEndWithAClearMessage) {
  SteadyProblem p;
  p.curve = std::make_shared<CubicCurve>(1.0, 1.0, 1.0, 2.0);
  p.gradient.kappa0 = 1e-2;
  p.height = 10.0;
  const std::vector<double> rates = {2.0, 2.5, 2.8, 2.9, 2.95, 2.98, 2.995, 3.2};
  for (double clustering : {0.0, 10.0}) {
  SCOPED_TRACE(clustering);
  SteadyOptions o;
  o.clustering = clustering;
  // The clustered grid is coarse far from the interface (h = 11 h_min): resolve it finely
  // enough that its stress error stays below the 1e-12 slack of the monotonicity check.
  o.cellsPerWidth = clustering > 0.0 ? 48.0 : 12.0;
  const auto results = solveSteadySweep(p, rates, o);
  ASSERT_EQ(results.size(), rates.size());
  bool ended = false;
  double shift = 0.0, spread = 0.0;
  for (std::size_t i = 0; i < rates.size(); ++i) {
    const auto& r = results[i];
    EXPECT_DOUBLE_EQ(r.rate, rates[i]);
    if (r.banded) {
      EXPECT_FALSE(ended) << "banded again after the branch ended, rate " << rates[i];
      EXPECT_TRUE(r.converged);
      // The thinning minority band lowers the stress (its interfaces attract), more and more as
      // the rate approaches the binodal, but never below the spinodal stress 1 - 2/(3 sqrt 3).
      // Slack: the spread of the cell stresses, the uncertainty of each selected stress.
      EXPECT_GE(1.0 - r.selectedStress, shift - r.stressSpread - spread) << rates[i];
      spread = r.stressSpread;
      EXPECT_GT(r.selectedStress, 1.0 - 2.0 / (3.0 * std::sqrt(3.0)));
      shift = 1.0 - r.selectedStress;
      EXPECT_NEAR(r.fractionHigh, (rates[i] - 1.0) / 2.0, 0.01) << rates[i];
    } else {
      ended = true;
      EXPECT_NE(r.message.find(rates[i] < 3.0 ? "ended" : "outside the binodal"), std::string::npos)
          << r.message;
      EXPECT_NEAR(r.selectedStress, p.curve->stress(rates[i]), 1e-12);
    }
  }
  EXPECT_TRUE(results[0].banded && results[1].banded && results[2].banded && results[3].banded);
  EXPECT_FALSE(results.back().banded);  // above the binodal
  EXPECT_NE(results.back().message.find("outside the binodal"), std::string::npos);
  }
}

TEST(HardCases, VeryDeepMinimumMatchesTheEqualAreaRoot) {
  // sigma = 0.01 g + 5 g exp(-g): maximum 1.84 near g = 1, minimum ~0.095 near g = 7.6, the
  // high plateau near g ~ 50: plateau rates differ by more than two decades.
  auto sigma = [](double g) { return 0.01 * g + 5.0 * g * std::exp(-g); };
  SteadyProblem p;
  p.curve = std::make_shared<BumpCurve>(0.01, 5.0, 1.0);
  p.gradient.kappa0 = 1e-3;
  p.height = 40.0;
  p.rate = 20.0;
  const auto r = solveSteady(p);
  ASSERT_TRUE(r.banded) << r.message;
  const double gMax = testing::bisection(
      [](double g) { return 0.01 + 5.0 * std::exp(-g) * (1.0 - g); }, 0.5, 1.5);
  const double gMin = testing::bisection(
      [](double g) { return 0.01 + 5.0 * std::exp(-g) * (1.0 - g); }, 3.0, 20.0);
  const double s = testing::equalAreaStress(sigma, [](double) { return 1.0; }, 0.0, gMax, gMin,
                                            500.0, sigma(gMin) + 1e-9, sigma(gMax) - 1e-9);
  EXPECT_NEAR(r.selectedStress, s, 1e-6);
  EXPECT_GT(r.rateHigh / r.rateLow, 100.0);
}

}  // namespace
}  // namespace rheoband::continuum
