// The model-free band fraction (coupling/band_fraction.hpp) against profiles whose answer is
// known: an exact tanh pair with narrow interfaces has fluid fraction 2h/L and plateaus g_lo and
// g_hi; identical windows have zero bootstrap error; flat noisy windows are not banded; the
// centred windows average to the band analysis's centred profile.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coupling/band_fraction.hpp"
#include "particle/observables/band_analysis.hpp"

using namespace rheoband;

namespace {
std::vector<double> tanhProfile(std::size_t bins, double length, double lo, double hi, double centre,
                                double halfWidth, double width, std::vector<double>* y = nullptr) {
  std::vector<double> g(bins);
  const double dy = length / static_cast<double>(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    const double yb = (static_cast<double>(b) + 0.5) * dy;
    if (y) y->push_back(yb);
    g[b] = particle::tanhPair(yb, lo, hi, centre, halfWidth, width, length);
  }
  return g;
}
}  // namespace

TEST(ThresholdFraction, ExactTanhPairGivesItsFraction) {
  const double L = 100.0;
  for (double f : {0.2, 1.0 / 3.0, 0.6}) {
    const auto g = tanhProfile(400, L, 0.2, 2.0, 37.0, 0.5 * f * L, 0.5);
    double fraction = 0, lo = 0, hi = 0;
    coupling::thresholdFractionOfProfile(g, L, {}, fraction, lo, hi);
    EXPECT_NEAR(fraction, f, 1e-3) << f;
    EXPECT_NEAR(lo, 0.2, 1e-6);
    EXPECT_NEAR(hi, 2.0, 1e-6);
  }
}

TEST(ThresholdFraction, IdenticalWindowsHaveNoBootstrapErrorAndBand) {
  const double L = 80.0;
  const auto g = tanhProfile(40, L, 0.5, 3.0, 40.0, 10.0, 1.0);
  const auto r = coupling::thresholdFraction(std::vector<std::vector<double>>(8, g), L);
  EXPECT_NEAR(r.fraction, 0.25, 0.01);  // 2 bins a diameter: linear interpolation, 1 % here
  EXPECT_NEAR(r.fractionSem, 0.0, 1e-12);
  EXPECT_EQ(r.windows, 8);
  EXPECT_EQ(r.resamples, 200);
  EXPECT_TRUE(r.banded);
}

TEST(ThresholdFraction, FlatNoisyWindowsAreNotBanded) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(1.0, 0.1);
  std::vector<std::vector<double>> windows(10, std::vector<double>(50));
  for (auto& w : windows) {
    for (auto& v : w) v = noise(rng);
  }
  const auto r = coupling::thresholdFraction(windows, 100.0);
  EXPECT_FALSE(r.banded);
  EXPECT_GT(r.fractionSem, 0.0);
}

TEST(ThresholdFraction, CentredWindowsAverageToTheCentredProfile) {
  const double L = 60.0;
  particle::FlowProfilesResult profiles;
  particle::BandAnalysis analysis;
  for (int w = 0; w < 5; ++w) {
    std::vector<double> y;
    particle::ProfileWindow win;
    win.localRate = tanhProfile(30, L, 0.3, 2.0, 7.0 + 9.0 * w, 8.0, 1.5, &y);
    profiles.y = y;
    win.timeEnd = w + 1.0;
    profiles.windows.push_back(win);
  }
  analysis.addWindows(profiles, L);
  const auto bands = analysis.result();
  const auto centred = coupling::centredWindowProfiles(profiles, bands, L);
  ASSERT_EQ(centred.size(), 5u);
  for (std::size_t b = 0; b < 30; ++b) {
    double m = 0;
    for (const auto& c : centred) m += c[b];
    EXPECT_NEAR(m / 5.0, bands.centredRate[b], 1e-12);
  }
  const auto r = coupling::thresholdFraction(centred, L);
  EXPECT_TRUE(r.banded);
  EXPECT_NEAR(r.fraction, 16.0 / 60.0, 0.03);
}
