// Band analysis: a synthetic two-band profile returns its widths, centre and interface width,
// across the periodic boundary too; the centre is tracked continuously across the boundary; a
// flat profile is not banded.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "particle/observables/band_analysis.hpp"

namespace rheoband::particle {
namespace {

struct Profile {
  std::vector<double> y, g, sem;
};

Profile synthetic(double length, int bins, double gl, double gh, double c, double h, double w,
                  double noise, unsigned seed) {
  Profile p;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> e(0.0, 1.0);
  for (int b = 0; b < bins; ++b) {
    const double y = (b + 0.5) * length / bins;
    p.y.push_back(y);
    p.g.push_back(tanhPair(y, gl, gh, c, h, w, length) + noise * e(rng));
    if (noise > 0.0) p.sem.push_back(noise);
  }
  return p;
}

TEST(BandAnalysis, NoiseFreeTwoBandProfileGivesBackItsParameters) {
  const double length = 100.0;
  for (double centre : {30.0, 96.0}) {  // the second band straddles the periodic boundary
    const Profile p = synthetic(length, 100, 0.2, 3.0, centre, 15.0, 2.5, 0.0, 1);
    const TanhPairFit f = fitTanhPair(p.y, p.g, {}, length);
    ASSERT_TRUE(f.converged);
    EXPECT_TRUE(f.banded);
    EXPECT_NEAR(f.gLow, 0.2, 1e-6);
    EXPECT_NEAR(f.gHigh, 3.0, 1e-6);
    EXPECT_NEAR(f.centre, centre, 1e-6);
    EXPECT_NEAR(f.halfWidth, 15.0, 1e-6);
    EXPECT_NEAR(f.interfaceWidth, 2.5, 1e-6);
    EXPECT_NEAR(f.fluidFraction, 0.3, 1e-8);
    EXPECT_NEAR(f.solidFraction, 0.7, 1e-8);
  }
}

TEST(BandAnalysis, NoisyProfileGivesParametersWithinTheirStatedErrors) {
  const double length = 100.0, noise = 0.05;
  const Profile p = synthetic(length, 100, 0.2, 3.0, 62.0, 22.0, 3.0, noise, 7);
  const TanhPairFit f = fitTanhPair(p.y, p.g, p.sem, length);
  ASSERT_TRUE(f.converged);
  EXPECT_TRUE(f.banded);
  EXPECT_NEAR(f.centre, 62.0, 4.0 * f.centreSem);
  EXPECT_NEAR(f.halfWidth, 22.0, 4.0 * f.halfWidthSem);
  EXPECT_NEAR(f.interfaceWidth, 3.0, 4.0 * f.interfaceWidthSem);
  EXPECT_NEAR(f.fluidFraction, 0.44, 4.0 * f.fluidFractionSem);
  EXPECT_NEAR(f.gHigh, 3.0, 4.0 * f.gHighSem);
  // the errors are informative, not just large
  EXPECT_LT(f.interfaceWidthSem, 0.1 * 3.0);
  EXPECT_LT(f.centreSem, 1.0);
  EXPECT_NEAR(f.chi2 / f.dof, 1.0, 0.5);
}

TEST(BandAnalysis, FlatProfileIsNotBanded) {
  const double length = 50.0;
  Profile p = synthetic(length, 50, 1.0, 1.0, 25.0, 10.0, 2.0, 0.02, 3);
  const TanhPairFit f = fitTanhPair(p.y, p.g, p.sem, length);
  EXPECT_FALSE(f.banded);
}

TEST(BandAnalysis, CentreIsTrackedAcrossThePeriodicBoundaryAndCentredProfileFitted) {
  const double length = 100.0;
  BandAnalysis analysis;
  std::vector<double> truth;
  for (int k = 0; k <= 20; ++k) {
    const double c = 80.5 + 2.0 * k;  // 80.5 ... 120.5: crosses y = L at k = 10
    const Profile p = synthetic(length, 100, 0.1, 2.0, std::fmod(c, length), 12.0, 2.0, 0.0, 1);
    analysis.addProfile(10.0 * k, p.y, p.g, {}, length);
    truth.push_back(c);
  }
  const BandResult r = analysis.result();
  ASSERT_EQ(r.centre.size(), truth.size());
  for (std::size_t k = 0; k < truth.size(); ++k) EXPECT_NEAR(r.centre[k], truth[k], 1e-5);
  EXPECT_DOUBLE_EQ(r.bandedFraction, 1.0);
  // Centres on bin centres: the centralised mean profile is the single profile, shifted.
  EXPECT_NEAR(r.centredFit.halfWidth, 12.0, 1e-5);
  EXPECT_NEAR(r.centredFit.interfaceWidth, 2.0, 1e-5);
  EXPECT_NEAR(r.centredFit.centre, 50.5, 1e-5);
}

}  // namespace
}  // namespace rheoband::particle
