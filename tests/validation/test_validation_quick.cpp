// Quick validation checks against the paper: each runs small single-threaded flow curves and
// checks a physical law or bound on the data (the slopes and margins recomputed here).
#include <gtest/gtest.h>

#include "tests/validation/common.hpp"

namespace rheoband {
namespace {

using validation_test::combinedSem;
using validation_test::scratch;
using validation_test::slopeOf;

TEST(ValidationQuick, BagnoldSlopeIsTwoWhereInertiaDominates) {
  const auto check = coupling::checkBagnold(scratch("bagnold"), false);
  ASSERT_EQ(check.curves.size(), 1u);
  const auto& c = check.curves[0];
  ASSERT_GE(c.points.back().rate / c.points.front().rate, 10.0 - 1e-9);  // at least a decade
  EXPECT_NEAR(slopeOf(c), 2.0, 0.1);
  EXPECT_NEAR(check.measured["slope"].get<double>(), slopeOf(c), 1e-9);
  EXPECT_EQ(check.pass, std::abs(slopeOf(c) - 2.0) <= 0.1);
}

TEST(ValidationQuick, CoordinationBracketsIsostaticAroundJamming) {
  const auto check = coupling::checkJammingBracket(scratch("bracket"), false);
  ASSERT_EQ(check.curves.size(), 2u);
  ASSERT_LT(check.curves[0].spec.phi, 0.843);
  ASSERT_GT(check.curves[1].spec.phi, 0.843);
  const auto below = check.curves[0].points[0].z;
  const auto above = check.curves[1].points[0].z;
  EXPECT_LT(below.mean + 3 * below.sem, 4.0);
  EXPECT_GT(above.mean - 3 * above.sem, 4.0);
  EXPECT_TRUE(check.pass);
}

TEST(ValidationQuick, AttractionGivesNegativeEnergyAndFiniteYieldStress) {
  const auto check = coupling::checkAttractiveYield(scratch("yield"), false);
  ASSERT_EQ(check.curves.size(), 2u);
  const auto& rep = check.curves[0];
  const auto& att = check.curves[1];
  ASSERT_EQ(rep.spec.u, 0.0);
  ASSERT_GT(att.spec.u, 0.0);
  ASSERT_LT(att.spec.phi, 0.843);
  EXPECT_GE(slopeOf(rep), 1.5);  // vanishes like gdot^2 (Bagnold) without attraction
  EXPECT_LE(slopeOf(att), 0.3);  // stays finite with it
  const auto e = att.points[0].energy;
  EXPECT_LT(e.mean + 3 * e.sem, 0.0);
  // every pair has V >= -2u^2, so E = sum V / N >= -u^2 z (both means of the same samples)
  const double u = att.spec.u;
  for (const auto& p : att.points) EXPECT_GE(p.energy.mean, -u * u * p.z.mean);
  for (const auto& p : rep.points) EXPECT_GE(p.energy.mean, 0.0);  // u = 0: V >= 0
  EXPECT_TRUE(check.pass);
}

TEST(ValidationQuick, FlowCurveIsNonMonotonicAtWeakDamping) {
  const auto check = coupling::checkNonMonotonic(scratch("nonmono"), false);
  ASSERT_EQ(check.curves.size(), 1u);
  const auto& p = check.curves[0].points;
  ASSERT_EQ(p.size(), 3u);
  ASSERT_LT(p[0].rate, p[1].rate);
  ASSERT_LT(p[1].rate, p[2].rate);
  EXPECT_GT(p[0].stress.mean - p[1].stress.mean, 3 * combinedSem(p[0].stress, p[1].stress));
  EXPECT_GT(p[2].stress.mean - p[1].stress.mean, 3 * combinedSem(p[2].stress, p[1].stress));
  EXPECT_TRUE(check.pass);
}

}  // namespace
}  // namespace rheoband
