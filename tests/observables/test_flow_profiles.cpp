// Profiles: an imposed affine flow gives a flat local rate equal to the imposed rate; the
// density, area-fraction, stress and contact profiles of a uniform packing are flat and sum to
// the totals; a two-slope velocity profile gives its two slopes back.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "particle/observables/flow_profiles.hpp"

namespace rheoband::particle {
namespace {

// Rows placed symmetrically inside each bin (4 rows per bin), so the mean y of a bin is its centre.
ParticleState affineLattice(double length, int rows, int columns, double rate, double strain) {
  ParticleState s;
  s.resize(static_cast<std::size_t>(rows * columns));
  std::size_t j = 0;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c, ++j) {
      const double y = (r + 0.5) * length / rows;
      double x = (c + 0.5) * length / columns + strain * (y - 0.5 * length);
      x -= length * std::floor(x / length);
      s.x[j] = x;
      s.y[j] = y;
      s.vx[j] = rate * (y - 0.5 * length);
      s.vy[j] = 0.0;
      s.species[j] = static_cast<std::uint8_t>(j % 2);
      s.diameter[j] = s.species[j] == 0 ? 1.0 : 1.4;
      s.id[j] = static_cast<std::int32_t>(j);
    }
  return s;
}

TEST(FlowProfiles, AffineFlowGivesAFlatLocalRateEqualToTheImposedRate) {
  const double length = 20.0, rate = 1e-3;
  const int bins = 20, rows = 80, columns = 20;
  FlowProfileOptions o;
  o.bins = bins;
  o.rate = rate;
  o.windowStrain = 0.5;
  FlowProfiles profiles(o);
  LeesEdwardsBox box(length);
  const std::size_t n = static_cast<std::size_t>(rows * columns);
  std::vector<double> stress(n), contacts(n);
  double stressSum = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    stress[j] = 0.01 * static_cast<double>(j % 2 + 1);  // the two species alternate along a row
    contacts[j] = j % 2 == 0 ? 4.0 : 6.0;
    stressSum += stress[j];
  }
  const double dt = 100.0;  // strain 0.1 per sample
  for (int step = 0; step < 20; ++step) {
    const double t = step * dt;
    box.setStrain(rate * t);
    profiles.sample(affineLattice(length, rows, columns, rate, rate * t), box, t, {&stress, &contacts});
  }
  profiles.closeWindow();
  const auto r = profiles.result();
  ASSERT_EQ(r.windows.size(), 4u);  // strain 0.5 per window; the fourth closed by hand
  ASSERT_EQ(r.localRate.size(), static_cast<std::size_t>(bins));
  const double binArea = length * length / bins;
  double areaPerRow = 0.0;
  for (int c = 0; c < columns; ++c) areaPerRow += 0.25 * std::numbers::pi * (c % 2 == 0 ? 1.0 : 1.96);
  for (std::size_t b = 0; b < r.localRate.size(); ++b) {
    EXPECT_NEAR(r.localRate[b], rate, 1e-12);
    EXPECT_NEAR(r.localRateSem[b], 0.0, 1e-12);
    EXPECT_NEAR(r.vx[b], rate * (r.y[b] - 0.5 * length), 1e-12);
    EXPECT_NEAR(r.density[b], static_cast<double>(n) / (length * length), 1e-12);
    EXPECT_NEAR(r.areaFraction[b], 4.0 * areaPerRow / binArea, 1e-12);
    EXPECT_NEAR(r.z[b], 5.0, 1e-12);
    // bins hold equal shares: the profile is the total stress sum_i W_i / area
    EXPECT_NEAR(r.stressXy[b], stressSum / (length * length), 1e-12);
  }
}

TEST(FlowProfiles, TwoSlopeVelocityProfileGivesItsSlopesAwayFromTheKinks) {
  const double length = 40.0, gSlow = 0.2e-3, gFast = 1.8e-3;
  const double rate = 0.5 * (gSlow + gFast);  // the velocity jump across the boundary is rate L
  const int bins = 40, rows = 160, columns = 10;
  ParticleState s = affineLattice(length, rows, columns, rate, 0.0);
  for (std::size_t j = 0; j < s.size(); ++j) {
    const double y = s.y[j];
    // v(y) continuous, slope gSlow below L/2 and gFast above, with v(L) - v(0) = rate L
    s.vx[j] = y < 0.5 * length ? gSlow * y : gSlow * 0.5 * length + gFast * (y - 0.5 * length);
  }
  FlowProfileOptions o;
  o.bins = bins;
  o.rate = rate;
  FlowProfiles profiles(o);
  LeesEdwardsBox box(length);
  profiles.sample(s, box, 0.0);
  profiles.closeWindow();
  const auto r = profiles.result();
  for (int b = 1; b < bins / 2 - 1; ++b) EXPECT_NEAR(r.localRate[static_cast<std::size_t>(b)], gSlow, 1e-12);
  for (int b = bins / 2 + 1; b < bins - 1; ++b) EXPECT_NEAR(r.localRate[static_cast<std::size_t>(b)], gFast, 1e-12);
  // across the periodic boundary the jump rate L closes the profile: the edge bins straddle the
  // kink at y = 0 = L, a centred difference over 1.5 bins of one slope and 0.5 of the other
  EXPECT_NEAR(r.localRate.front(), 0.5 * (1.5 * gSlow + 0.5 * gFast), 1e-12);
  EXPECT_NEAR(r.localRate.back(), 0.5 * (0.5 * gSlow + 1.5 * gFast), 1e-12);
  double mean = 0.0;
  for (double g : r.localRate) mean += g / bins;
  EXPECT_NEAR(mean, rate, 1e-12);  // the profile integrates to the imposed rate
}

TEST(FlowProfiles, NormalStressSumsToTheTotalAndCavitiesAverageOverTheSamplesCarryingThem) {
  const double length = 20.0;
  const int bins = 10, rows = 40, columns = 20;
  const std::size_t n = static_cast<std::size_t>(rows * columns);
  ParticleState s = affineLattice(length, rows, columns, 0.0, 0.0);
  std::vector<double> normal(n);
  double lowerHalf = 0.0, total = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    normal[j] = 1e-3 * (1.0 + static_cast<double>(j % 7));
    total += normal[j];
    if (s.y[j] < 0.5 * length) lowerHalf += normal[j];
  }
  FlowProfileOptions o;
  o.bins = bins;
  o.windowStrain = 1.0;
  FlowProfiles profiles(o);
  LeesEdwardsBox box(length);
  std::vector<double> cavityA(bins, 0.0), cavityB(bins, 0.0);
  for (int b = 0; b < bins; ++b) {
    cavityA[static_cast<std::size_t>(b)] = 0.1 * b;
    cavityB[static_cast<std::size_t>(b)] = 0.3;
  }
  // three samples, two carrying cavities: the window's cavity is the mean of those two
  profiles.sample(s, box, 0.0, {nullptr, nullptr, &normal, &cavityA});
  profiles.sample(s, box, 1.0, {nullptr, nullptr, &normal, nullptr});
  profiles.sample(s, box, 2.0, {nullptr, nullptr, &normal, &cavityB});
  profiles.closeWindow();
  const auto r = profiles.result();
  ASSERT_TRUE(r.hasNormalStress);
  ASSERT_TRUE(r.hasCavities);
  ASSERT_EQ(r.windows.size(), 1u);
  EXPECT_EQ(r.windows[0].cavitySamples, 2u);
  const double binArea = length * length / bins;
  double sum = 0.0, lower = 0.0;
  for (int b = 0; b < bins; ++b) {
    const auto k = static_cast<std::size_t>(b);
    sum += r.normalStress[k] * binArea;
    if (b < bins / 2) lower += r.normalStress[k] * binArea;
    EXPECT_NEAR(r.cavityFraction[k], 0.5 * (0.1 * b + 0.3), 1e-15);
  }
  EXPECT_NEAR(sum, total, 1e-12 * total);  // the bins partition the cell
  EXPECT_NEAR(lower, lowerHalf, 1e-12 * total);
}

TEST(FlowProfiles, RejectsMismatchedInputs) {
  FlowProfiles profiles;
  ParticleState s = affineLattice(10.0, 10, 10, 0.0, 0.0);
  std::vector<double> wrongSize(3, 0.0);
  EXPECT_THROW(profiles.sample(s, LeesEdwardsBox(10.0), 0.0, {&wrongSize, nullptr}), std::invalid_argument);
  EXPECT_THROW(profiles.sample(s, LeesEdwardsBox(10.0), 0.0, {nullptr, nullptr, &wrongSize}), std::invalid_argument);
  EXPECT_THROW(profiles.sample(s, LeesEdwardsBox(10.0), 0.0, {nullptr, nullptr, nullptr, &wrongSize}),
               std::invalid_argument);
  FlowProfileOptions o;
  o.bins = 2;
  EXPECT_THROW(FlowProfiles{o}, std::invalid_argument);
}

}  // namespace
}  // namespace rheoband::particle
