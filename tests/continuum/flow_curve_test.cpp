// Flow curves: slopes against central differences, the factory's checks, the equal-area pair.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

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
  for (double g : {0.05, 0.3, 1.0, 2.7, 5.0}) {
    for (const FlowCurve* c :
         std::initializer_list<const FlowCurve*>{&cubic, &bump, &hb, &bagnold, &composite}) {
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
