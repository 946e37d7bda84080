// Flow curves: slopes against central differences, the factory's checks, the equal-area pair.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "continuum/equal_area.hpp"
#include "continuum/flow_curve.hpp"

namespace rheoband::continuum {
namespace {

void expectSlopeMatches(const FlowCurve& c, double g) {
  const double h = 1e-5 * std::max(1.0, std::abs(g));
  const double fd = (c.stress(g + h) - c.stress(g - h)) / (2.0 * h);
  EXPECT_NEAR(c.slope(g), fd, 1e-6 * std::max(1.0, std::abs(fd))) << c.name() << " at " << g;
}

TEST(FlowCurve, SlopesMatchCentralDifferences) {
  const CubicCurve cubic(1.0, 2.0, 0.7, 3.0);
  const BumpCurve bump(0.1, 2.0, 1.3);
  const HerschelBulkleyCurve hb(0.5, 1.2, 0.5, 1e-2, 0.3, 0.4);
  const BagnoldCurve bagnold(0.2, 1.5);
  const CompositeCurve composite(1.0, 2.0, 1.5, 0.1, 0.3);
  const AttractivePowerCurve attractivePower(1.0, 2.0, 2.5, 0.3, 1.4);
  const HerschelBulkleyCurve bareHb(0.5, 1.2, 0.5, 0.0);
  for (double g : {0.05, 0.3, 1.0, 2.7, 5.0}) {
    for (const FlowCurve* c : std::initializer_list<const FlowCurve*>{
             &cubic, &bump, &hb, &bagnold, &composite, &attractivePower, &bareHb}) {
      expectSlopeMatches(*c, g);
    }
  }
}

TEST(FlowCurve, CubicValues) {
  const CubicCurve c(1.0, 1.0, 1.0, 2.0);
  EXPECT_DOUBLE_EQ(c.stress(1.0), 1.0);
  EXPECT_DOUBLE_EQ(c.stress(3.0), 1.0);
  EXPECT_DOUBLE_EQ(c.stress(2.0), 1.0);
  EXPECT_DOUBLE_EQ(c.stress(4.0), 1.0 + 8.0 - 2.0);
}

TEST(FlowCurve, RegularizedYieldStressTendsToTheYieldStress) {
  // (sigma_y + k g^n)(1 - exp(-g/eps)): at g = 50 eps the factor is 1 - e^-50.
  const HerschelBulkleyCurve hb(2.0, 1.0, 0.5, 1e-4);
  EXPECT_NEAR(hb.stress(5e-3), 2.0 + std::sqrt(5e-3), 1e-12);
  EXPECT_DOUBLE_EQ(hb.stress(0.0), 0.0);
  EXPECT_DOUBLE_EQ(hb.parameters().at("regularization"), 1e-4);
}

TEST(FlowCurve, FitFormsHaveTheirFormulas) {
  // The forms the fit uses: the bare Herschel-Bulkley (regularization 0) and attractive_power.
  const HerschelBulkleyCurve bare(-1e-3, 5e-2, 0.5, 0.0);
  const AttractivePowerCurve power(3e-3, 1e3, 2.0, 0.1, 1.5);
  for (double g : {1e-4, 3e-3, 0.1}) {
    EXPECT_NEAR(bare.stress(g), -1e-3 + 5e-2 * std::sqrt(g), 1e-17);
    EXPECT_NEAR(bare.slope(g), 0.5 * 5e-2 / std::sqrt(g), 1e-15 / std::sqrt(g));
    const double x = g * 1e3;
    EXPECT_NEAR(power.stress(g), 3e-3 / (1.0 + x * x) + 0.1 * std::pow(g, 1.5), 1e-17);
    EXPECT_NEAR(power.slope(g),
                -3e-3 * 2.0 * x * 1e3 / ((1.0 + x * x) * (1.0 + x * x)) + 0.15 * std::sqrt(g),
                1e-13);
  }
}

TEST(DecreasingIntervals, RootsOfTheCubicSlopeAndOpenEnds) {
  // sigma' = 3 (g - 2)^2 - 1 < 0 on (2 - 1/sqrt 3, 2 + 1/sqrt 3).
  const CubicCurve c(1.0, 1.0, 1.0, 2.0);
  auto slope = [&](double g) { return c.slope(g); };
  std::vector<double> rates;
  for (int i = 0; i <= 40; ++i) rates.push_back(0.1 * i);
  const auto runs = decreasingIntervals(slope, rates);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_NEAR(runs[0].low, 2.0 - 1.0 / std::sqrt(3.0), 2e-15);
  EXPECT_NEAR(runs[0].high, 2.0 + 1.0 / std::sqrt(3.0), 2e-15);
  EXPECT_FALSE(runs[0].lowOpen || runs[0].highOpen);
  // Samples starting inside the run: the low end is the first sample and open.
  const auto inside = decreasingIntervals(slope, {2.0, 2.5, 3.0});
  ASSERT_EQ(inside.size(), 1u);
  EXPECT_TRUE(inside[0].lowOpen);
  EXPECT_EQ(inside[0].low, 2.0);
  EXPECT_FALSE(inside[0].highOpen);
  // A NaN slope counts as stable: it splits a run.
  auto holed = [&](double g) { return g == 2.0 ? std::nan("") : c.slope(g); };
  EXPECT_EQ(decreasingIntervals(holed, {1.5, 1.8, 2.0, 2.2, 2.5}).size(), 2u);
  EXPECT_TRUE(decreasingIntervals(slope, {0.0, 1.0, 3.0, 4.0}).empty());
}

TEST(FlowCurve, FactoryBuildsEveryModelAndChecksParameters) {
  auto c = makeFlowCurve("cubic", {{"sigma_star", 1}, {"a", 1}, {"delta", 1}, {"g_m", 2}});
  EXPECT_DOUBLE_EQ(c->stress(3.0), 1.0);
  auto b = makeFlowCurve("bump", {{"eta", 0.1}, {"A", 2}, {"g0", 1}});
  EXPECT_DOUBLE_EQ(b->stress(1.0), 0.1 + 2.0 * std::exp(-1.0));
  auto hb = makeFlowCurve("herschel_bulkley", {{"sigma_y", 1}, {"k", 1}, {"n", 0.5}});
  EXPECT_DOUBLE_EQ(hb->parameters().at("regularization"), 1e-3);  // reported default
  EXPECT_THROW(makeFlowCurve("cubic", {{"sigma_star", 1}, {"a", -1}, {"delta", 1}, {"g_m", 2}},
                             "continuum.flow_curve"),
               std::invalid_argument);
  EXPECT_THROW(makeFlowCurve("cubic", {{"a", 1}}), std::invalid_argument);
  EXPECT_THROW(makeFlowCurve("spline", {}), std::invalid_argument);
  EXPECT_THROW(makeFlowCurve("bump", {{"eta", 0.1}, {"A", 2}, {"g0", 1}, {"typo", 1}}),
               std::invalid_argument);
  try {
    makeFlowCurve("bump", {{"eta", 0.1}, {"A", 2}, {"g0", -1}}, "continuum.flow_curve");
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "continuum.flow_curve.g0 = -1 is outside the allowed range (0, inf)");
  }
}

TEST(EqualArea, CubicPairIsExact) {
  const CubicCurve c(1.0, 1.0, 1.0, 2.0);
  const auto b = equalAreaPair(c, Gradient{});
  ASSERT_TRUE(b.has_value());
  EXPECT_NEAR(b->stress, 1.0, 1e-12);
  EXPECT_NEAR(b->rateLow, 1.0, 1e-10);
  EXPECT_NEAR(b->rateHigh, 3.0, 1e-10);
  EXPECT_NEAR(b->spinodalLow, 2.0 - 1.0 / std::sqrt(3.0), 1e-10);
  EXPECT_NEAR(b->spinodalHigh, 2.0 + 1.0 / std::sqrt(3.0), 1e-10);
}

TEST(EqualArea, MonotonicCurveHasNoPair) {
  EXPECT_FALSE(equalAreaPair(BagnoldCurve(0.1, 1.0), Gradient{}).has_value());
  EXPECT_FALSE(equalAreaPair(HerschelBulkleyCurve(1.0, 1.0, 0.5, 1e-3), Gradient{}).has_value());
  EXPECT_FALSE(equalAreaPair(BumpCurve(0.5, 2.0, 1.0), Gradient{}).has_value());  // too weak a bump
}

}  // namespace
}  // namespace rheoband::continuum
