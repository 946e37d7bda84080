// Slow validation checks (label validation): each runs several flow curves (minutes of CPU) and
// asserts the paper's claim in the form of the check's criterion, recomputed from the data where
// it is a simple function of it. A failure here is a physics disagreement to report, not a bug
// to hide: docs/validation.md gives the numbers.
#include <gtest/gtest.h>

#include "tests/validation/common.hpp"

namespace rheoband {
namespace {

using validation_test::scratch;

TEST(ValidationFull, JammingPointFromCoordinationAndYieldStress) {
  const auto check = coupling::checkJammingScan(scratch("jamming"), false);
  const auto& m = check.measured;
  EXPECT_NEAR(m["phi_J_from_z"].get<double>(), 0.843, 0.02);
  EXPECT_NEAR(m["phi_J_from_sigma_y"].get<double>(), 0.843, 0.02);
  // z grows with phi at the lowest rate (more contacts in a denser packing)
  for (std::size_t i = 1; i < check.curves.size(); ++i)
    EXPECT_GT(check.curves[i].points[0].z.mean, check.curves[i - 1].points[0].z.mean);
}

TEST(ValidationFull, EnergyScalesWithUSquaredAndTauAWithOneOverU) {
  const auto check = coupling::checkAttractionScaling(scratch("attraction"), false);
  for (const auto& c : check.curves) {
    const double u = c.spec.u;
    for (const auto& p : c.points) EXPECT_GE(p.energy.mean, -u * u * p.z.mean);  // V >= -2u^2
  }
  EXPECT_LE(check.measured["E_over_u2_max_relative_deviation"].get<double>(), 0.15);
  EXPECT_LE(check.measured["z_cross_over_u_max_factor"].get<double>(), 1.5);
}

TEST(ValidationFull, SmallerDampingDeepensTheDip) {
  const auto check = coupling::checkDamping(scratch("damping"), false);
  EXPECT_TRUE(check.pass) << check.measured.dump();
}

TEST(ValidationFull, MinimumAndCoordinationDropCollapseAgainstRateTimesTauA) {
  const auto check = coupling::checkTauACollapse(scratch("tau_a"), false);
  ASSERT_EQ(check.curves.size(), 3u);
  for (const auto& c : check.curves) {
    for (std::size_t i = 0; i < c.points.size(); ++i)  // the same gdot/u grid for every u
      EXPECT_NEAR(c.points[i].rate / c.spec.u, check.curves[0].points[i].rate / check.curves[0].spec.u, 1e-9);
  }
  EXPECT_TRUE(check.pass) << check.measured.dump();
}

TEST(ValidationFull, NegativePressureAtLowPhiWithAttraction) {
  const auto check = coupling::checkNegativePressure(scratch("pressure"), false);
  bool negative = false;
  for (const auto& p : check.curves[0].points)
    negative = negative || p.pressure.mean + 3 * p.pressure.sem < 0.0;
  EXPECT_TRUE(negative) << check.measured.dump();
}

}  // namespace
}  // namespace rheoband
