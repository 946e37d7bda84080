// Band densities: on a synthetic centred profile with known plateau densities (values exact in
// binary), the plateau bins are the lowest quarter and highest tenth of the mean rate profile
// (interface bins stay out), each band's density has the exact mean, standard error, slope and
// slope error, and a fast band that dilates linearly with strain is flagged as drifting while a
// slow band that only scatters is not.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "particle/observables/band_density.hpp"

namespace rheoband::particle {
namespace {

// 20 bins: fast band 8-11 (plateau 9, 10), interfaces 6, 7, 12, 13, slow elsewhere (its lowest
// rates, the plateau, at 0, 1, 2, 18, 19).
std::vector<double> rateProfile() {
  std::vector<double> g(20, 0.1);
  for (int b : {0, 1, 2, 18, 19}) g[b] = 0.05;
  for (int b : {6, 7, 12, 13}) g[b] = 0.5;
  g[8] = g[11] = 1.0;
  g[9] = g[10] = 1.2;
  return g;
}

constexpr double kD = 1.0 / 64.0;  // the slow band's scatter from window to window

std::vector<double> areaProfile(int window, double strain) {
  std::vector<double> a(20, 0.6875);
  const double slow = 0.6875 + (window % 2 == 0 ? -kD : kD);
  const double fast = 0.625 + strain / 128.0;
  for (int b : {0, 1, 2, 18, 19}) a[b] = slow;
  for (int b : {6, 7, 12, 13}) a[b] = 0.5;  // interfaces: must not enter either band
  for (int b : {8, 9, 10, 11}) a[b] = fast;
  return a;
}

TEST(BandDensities, SyntheticProfileGivesItsPlateauDensitiesAndTrends) {
  BandDensities densities;
  for (int w = 0; w < 4; ++w) {
    const double strain = 1.0 + w;
    densities.addWindow(strain, rateProfile(), areaProfile(w, strain));
  }
  const BandDensityResult r = densities.result();
  EXPECT_EQ(r.lowBins, (std::vector<std::size_t>{0, 1, 2, 18, 19}));
  EXPECT_EQ(r.highBins, (std::vector<std::size_t>{9, 10}));
  ASSERT_EQ(r.windows.size(), 4u);
  EXPECT_EQ(r.windows[0].phiLow, 0.6875 - kD);
  EXPECT_EQ(r.windows[3].phiHigh, 0.625 + 4.0 / 128.0);
  // slow band: +-d about 0.6875; sem = d / sqrt(3); slope 0.4 d, its error d sqrt(0.32)
  EXPECT_DOUBLE_EQ(r.low.mean, 0.6875);
  EXPECT_DOUBLE_EQ(r.low.sem, kD / std::sqrt(3.0));
  EXPECT_DOUBLE_EQ(r.low.slope, 0.4 * kD);
  EXPECT_DOUBLE_EQ(r.low.slopeSem, kD * std::sqrt(0.32));
  EXPECT_FALSE(r.low.drifting);
  // fast band: 0.625 + strain / 128 exactly
  EXPECT_EQ(r.high.mean, 0.625 + 2.5 / 128.0);
  EXPECT_EQ(r.high.slope, 1.0 / 128.0);
  EXPECT_EQ(r.high.slopeSem, 0.0);
  EXPECT_EQ(r.high.change, 3.0 / 128.0);
  EXPECT_TRUE(r.high.drifting);
  // whole height: (12 x 0.6875 + 4 x 0.5 + 4 x mean fast) / 20
  EXPECT_NEAR(r.phiMean, (12 * 0.6875 + 2.0 + 4 * (0.625 + 2.5 / 128.0)) / 20.0, 1e-15);
}

TEST(BandDensities, VoidsInTheFastBandLeaveItsParticlePhaseAsDenseAsTheSlowBand) {
  // the fast band's deficit is all cavity: phi = 0.6875 (1 - c), c = 1/4 on its plateau, so its
  // particle phase is exactly at the slow band's 0.6875; the normal stress is the same in both
  BandDensities densities;
  for (int w = 0; w < 3; ++w) {
    std::vector<double> area(20, 0.6875), cavity(20, 0.0), normal(20, 6e-4 + 1e-5 * w);
    for (int b : {8, 9, 10, 11}) {
      cavity[b] = 0.25;
      area[b] = 0.6875 * 0.75;
    }
    densities.addWindow(1.0 + w, rateProfile(), area, {normal, cavity});
  }
  const BandDensityResult r = densities.result();
  ASSERT_TRUE(r.hasNormalStress);
  ASSERT_TRUE(r.hasCavities);
  EXPECT_EQ(r.high.mean, 0.6875 * 0.75);
  EXPECT_EQ(r.cavityHigh.mean, 0.25);
  EXPECT_EQ(r.cavityLow.mean, 0.0);
  EXPECT_EQ(r.materialHigh.mean, 0.6875);
  EXPECT_EQ(r.materialLow.mean, 0.6875);
  EXPECT_EQ(r.materialHigh.sem, 0.0);
  EXPECT_NEAR(r.normalLow.mean, 6.1e-4, 1e-18);
  EXPECT_NEAR(r.normalHigh.mean, 6.1e-4, 1e-18);
  EXPECT_NEAR(r.normalHigh.slope, 1e-5, 1e-18);
}

TEST(BandDensities, OneWindowHasNoErrorsAndNoTrend) {
  BandDensities densities;
  densities.addWindow(1.0, rateProfile(), areaProfile(0, 1.0));
  const BandDensityResult r = densities.result();
  EXPECT_EQ(r.low.mean, 0.6875 - kD);
  EXPECT_TRUE(std::isnan(r.low.sem));
  EXPECT_TRUE(std::isnan(r.high.slope));
  EXPECT_FALSE(r.high.drifting);
}

TEST(BandDensities, MismatchedProfilesAreAnError) {
  BandDensities densities;
  EXPECT_THROW(densities.addWindow(1.0, rateProfile(), std::vector<double>(19, 0.7)), std::invalid_argument);
  EXPECT_THROW(densities.addWindow(1.0, rateProfile(), areaProfile(0, 1.0), {std::vector<double>(19, 0.0), {}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace rheoband::particle
