// S(q): Bragg peaks of a lattice, the ideal gas, FFT against the exact sum, the partial identity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "particle/observables/structure_factor.hpp"

namespace rheoband::particle {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// A triangular lattice of nx columns and ny (even) rows in the square cell, rows alternately
// shifted by half a spacing: a Bravais lattice with e1 = (L/nx, 0), e2 = (L/(2 nx), L/ny). With
// ny/nx = 30/26 it is within 0.1 % of the perfect triangle (the square cell admits none exactly).
// The configuration is then sheared affinely by `strain`, which keeps it periodic in the sheared cell.
ParticleState lattice(int nx, int ny, double length, double strain) {
  ParticleState s;
  s.resize(static_cast<std::size_t>(nx * ny));
  std::size_t j = 0;
  for (int r = 0; r < ny; ++r)
    for (int i = 0; i < nx; ++i, ++j) {
      const double y = r * length / ny;
      double x = (i + 0.5 * (r % 2)) * length / nx + strain * y;
      x -= length * std::floor(x / length);
      s.x[j] = x;
      s.y[j] = y;
      s.species[j] = static_cast<std::uint8_t>(j % 2);
      s.diameter[j] = 1.0;
      s.id[j] = static_cast<std::int32_t>(j);
    }
  return s;
}

ParticleState idealGas(std::size_t n, double length, double smallFraction, unsigned seed) {
  ParticleState s;
  s.resize(n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t j = 0; j < n; ++j) {
    s.x[j] = length * u(rng);
    s.y[j] = length * u(rng);
    s.species[j] = u(rng) < smallFraction ? 0 : 1;
    s.diameter[j] = s.species[j] == 0 ? 1.0 : 1.4;
    s.id[j] = static_cast<std::int32_t>(j);
  }
  return s;
}

// A liquid-like configuration: a square lattice with strong random displacements.
ParticleState jittered(std::size_t side, double length, unsigned seed) {
  ParticleState s = idealGas(side * side, length, 0.5, seed);
  std::mt19937_64 rng(seed + 7);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (std::size_t j = 0; j < s.size(); ++j) {
    const double a = length / static_cast<double>(side);
    double x = (static_cast<double>(j % side) + 0.5 + u(rng)) * a;
    double y = (static_cast<double>(j / side) + 0.5 + u(rng)) * a;
    s.x[j] = x - length * std::floor(x / length);
    s.y[j] = y - length * std::floor(y / length);
  }
  return s;
}

double modeS(const DensityModes& m, std::size_t i, double n) {
  return std::norm(m.rho0[i] + m.rho1[i]) / n;
}

// Reciprocal vectors of the sheared particle lattice from its own primitive vectors, on the
// half plane the code evaluates (qx > 0, or qx = 0), with the full-plane weight (2 or 1).
std::vector<std::pair<double, double>> braggVectors(int nx, int ny, double length, double strain,
                                                    double qMax) {
  const double e1x = length / nx, e1y = 0.0;
  const double e2y = length / ny, e2x = length / (2.0 * nx) + strain * e2y;
  const double det = e1x * e2y - e1y * e2x;
  // b1 . e1 = 2 pi, b1 . e2 = 0, b2 . e1 = 0, b2 . e2 = 2 pi
  const double b1x = kTwoPi * e2y / det, b1y = -kTwoPi * e2x / det;
  const double b2x = -kTwoPi * e1y / det, b2y = kTwoPi * e1x / det;
  std::vector<std::pair<double, double>> out;
  for (int m1 = -60; m1 <= 60; ++m1)
    for (int m2 = -60; m2 <= 60; ++m2) {
      const double qx = m1 * b1x + m2 * b2x, qy = m1 * b1y + m2 * b2y;
      const double q = std::hypot(qx, qy);
      if (q == 0.0 || q > qMax) continue;
      if (qx > 1e-9) out.emplace_back(q, 2.0);
      else if (std::abs(qx) <= 1e-9) out.emplace_back(q, 1.0);
    }
  std::sort(out.begin(), out.end());
  return out;
}

class LatticeTest : public ::testing::TestWithParam<double> {};

TEST_P(LatticeTest, DirectSumGivesBraggPeaksOfHeightNAtTheLatticeVectorsAndZeroElsewhere) {
  const double strain = GetParam();
  const int nx = 26, ny = 30;
  const double length = 26.0;
  LeesEdwardsBox box(length);
  box.setStrain(strain);
  const ParticleState s = lattice(nx, ny, length, strain);
  const double n = static_cast<double>(s.size());
  const DensityModes m = densityModesDirect(s, box, 10.0);
  std::vector<double> bragg;
  for (std::size_t i = 0; i < m.h.size(); ++i) {
    const double S = modeS(m, i, n);
    if (S > 0.5 * n) {
      EXPECT_NEAR(S, n, 1e-9 * n);
      bragg.push_back(std::hypot(m.qx[i], m.qy[i]));
    } else {
      EXPECT_LT(S, 1e-12);
    }
  }
  std::sort(bragg.begin(), bragg.end());
  const auto expected = braggVectors(nx, ny, length, strain, 10.0);
  ASSERT_EQ(bragg.size(), expected.size());
  for (std::size_t i = 0; i < bragg.size(); ++i) EXPECT_NEAR(bragg[i], expected[i].first, 1e-9);
  // The first shell sits near the perfect-triangle value 4 pi / (sqrt(3) a) when unsheared.
  if (strain == 0.0) {
    EXPECT_NEAR(expected.front().first, 4.0 * std::numbers::pi / (std::sqrt(3.0) * length / nx), 0.01);
  }
}

TEST_P(LatticeTest, FftPathReproducesTheBraggPeaks) {
  const double strain = GetParam();
  const int nx = 26, ny = 30;
  const double length = 26.0;
  LeesEdwardsBox box(length);
  box.setStrain(strain);
  const ParticleState s = lattice(nx, ny, length, strain);
  const double n = static_cast<double>(s.size());
  StructureFactor sf;
  const DensityModes m = sf.modes(s, box);
  const DensityModes exact = densityModesDirect(s, box, 10.0);
  ASSERT_EQ(m.h.size(), exact.h.size());
  double worstOff = 0.0;
  for (std::size_t i = 0; i < m.h.size(); ++i) {
    ASSERT_EQ(m.h[i], exact.h[i]);
    ASSERT_EQ(m.k[i], exact.k[i]);
    const double S = modeS(m, i, n), Se = modeS(exact, i, n);
    if (Se > 0.5 * n) {
      EXPECT_NEAR(S, n, 1e-3 * n);
    } else {
      worstOff = std::max(worstOff, S);
    }
  }
  // Off the lattice the FFT leaves only aliasing residue, far below one Bragg peak.
  EXPECT_LT(worstOff, 1e-4 * n);
}

INSTANTIATE_TEST_SUITE_P(Strains, LatticeTest, ::testing::Values(0.0, 0.37, 0.8));

TEST(StructureFactor, RadialBinsOfTheLatticeHoldNTimesTheirShareOfBraggVectors) {
  const int nx = 26, ny = 30;
  const double length = 26.0;
  LeesEdwardsBox box(length);
  const ParticleState s = lattice(nx, ny, length, 0.0);
  StructureFactorOptions o;
  o.method = StructureFactorMethod::kDirect;
  o.peakQMin = 1.0;
  o.peakQMax = 8.0;
  o.binWidth = 0.1234;  // incommensurate with the lattice, so no Bragg vector sits on a bin edge
  StructureFactor sf(o);
  sf.sample(s, box);
  const auto r = sf.result();
  const auto bragg = braggVectors(nx, ny, length, 0.0, 10.0);
  const double width = o.binWidth;
  const double n = static_cast<double>(s.size());
  ASSERT_FALSE(r.q.empty());
  std::size_t peakBin = r.q.size();
  for (std::size_t b = 0; b < r.q.size(); ++b) {
    const double bin = std::floor(r.q[b] / width + 0.5);  // bins centred on multiples of the width
    double inBin = 0.0;  // Bragg vectors of the full plane in this bin
    for (const auto& g : bragg)
      if (std::floor(g.first / width + 0.5) == bin) inBin += g.second;
    EXPECT_NEAR(r.S[b], n * inBin / r.vectors[b], 1e-9 * n);
    if (bin == std::floor(bragg.front().first / width + 0.5)) peakBin = b;
  }
  // The first shell is the largest S of the window: q* is its bin, S* its value.
  ASSERT_LT(peakBin, r.q.size());
  EXPECT_DOUBLE_EQ(r.peakQ, r.q[peakBin]);
  EXPECT_DOUBLE_EQ(r.peakS, r.S[peakBin]);
  EXPECT_LE(std::abs(r.peakQ - bragg.front().first), width);
}

TEST(StructureFactor, IdealGasAveragesToOneWithPartialsTwoN0OverNAndZero) {
  const double length = 60.0;
  LeesEdwardsBox box(length);
  box.setStrain(0.23);
  const ParticleState s = idealGas(4000, length, 0.3, 11);
  const double n = static_cast<double>(s.size());
  const DensityModes m = densityModesDirect(s, box, 10.0);
  double sum = 0.0, sum00 = 0.0, sum01 = 0.0;
  for (std::size_t i = 0; i < m.h.size(); ++i) {
    sum += modeS(m, i, n);
    sum00 += 2.0 * std::norm(m.rho0[i]) / n;
    sum01 += 2.0 * std::real(m.rho0[i] * std::conj(m.rho1[i])) / n;
  }
  const double modes = static_cast<double>(m.h.size());
  // For independent uniform positions <S(q)> = 1 exactly at every q != 0 of the reciprocal
  // lattice, and S(q) is exponentially distributed (unit variance): the mean over the modes
  // scatters by 1/sqrt(modes).
  const double tolerance = 4.0 / std::sqrt(modes);
  EXPECT_NEAR(sum / modes, 1.0, tolerance);
  EXPECT_NEAR(sum00 / modes, 2.0 * static_cast<double>(m.n0) / n, 2.0 * tolerance);
  EXPECT_NEAR(sum01 / modes, 0.0, 2.0 * tolerance);
}

TEST(StructureFactor, PartialsSatisfyTheIdentityExactlyForBothMethodsAndAnyComposition) {
  const double length = 40.0;
  for (double fraction : {0.5, 0.2}) {
    for (auto method : {StructureFactorMethod::kFft, StructureFactorMethod::kDirect}) {
      LeesEdwardsBox box(length);
      box.setStrain(-0.41);
      StructureFactorOptions o;
      o.method = method;
      StructureFactor sf(o);
      sf.sample(idealGas(1500, length, fraction, 3), box);
      sf.sample(jittered(38, length, 5), box);
      const auto r = sf.result();
      ASSERT_GT(r.q.size(), 10u);
      for (std::size_t b = 0; b < r.q.size(); ++b)
        EXPECT_NEAR(r.S[b], 0.5 * (r.S00[b] + r.S11[b]) + r.S01[b], 1e-12 * (1.0 + r.S[b]));
    }
  }
}

// Largest relative difference between the FFT and the exact radial S(q), bins up to q = 10.
double fftError(const ParticleState& s, const LeesEdwardsBox& box, double oversampling, int order,
                bool interlace) {
  StructureFactorOptions o;
  o.oversampling = oversampling;
  o.assignmentOrder = order;
  o.interlace = interlace;
  StructureFactor fft(o);
  o.method = StructureFactorMethod::kDirect;
  StructureFactor direct(o);
  fft.sample(s, box);
  direct.sample(s, box);
  const auto a = fft.result(), b = direct.result();
  EXPECT_EQ(a.q.size(), b.q.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.q.size(); ++i) worst = std::max(worst, std::abs(a.S[i] - b.S[i]) / b.S[i]);
  return worst;
}

TEST(StructureFactor, FftMatchesTheDirectSumBelowOnePerMilleAndConvergesWithTheGrid) {
  const double length = 50.0;
  LeesEdwardsBox box(length);
  box.setStrain(0.3);
  const ParticleState s = jittered(50, length, 17);
  const double e10 = fftError(s, box, 1.0, 4, true);
  const double e15 = fftError(s, box, 1.5, 4, true);
  const double e20 = fftError(s, box, 2.0, 4, true);
  const double e30 = fftError(s, box, 3.0, 4, true);
  const double cic = fftError(s, box, 1.5, 2, false);
  RecordProperty("error_oversampling_1.0", std::to_string(e10));
  RecordProperty("error_oversampling_1.5", std::to_string(e15));
  RecordProperty("error_oversampling_2.0", std::to_string(e20));
  RecordProperty("error_oversampling_3.0", std::to_string(e30));
  RecordProperty("error_cic_no_interlace_1.5", std::to_string(cic));
  EXPECT_LT(e15, 1e-3);  // the default grid is within 1e-3 of the direct sum
  EXPECT_LT(e20, e10);
  EXPECT_LT(e30, e15);
  EXPECT_GT(cic, e15);   // the PCS window with interlacing is what buys the accuracy
}

TEST(StructureFactor, AverageOfTwoSamplesHasTheMeanAndHalfTheDifferenceAsError) {
  const double length = 30.0;
  LeesEdwardsBox box(length);
  box.setStrain(0.1);
  StructureFactorOptions o;
  o.method = StructureFactorMethod::kDirect;
  StructureFactor a(o), b(o), both(o);
  const ParticleState sa = idealGas(900, length, 0.5, 21), sb = jittered(30, length, 22);
  a.sample(sa, box);
  b.sample(sb, box);
  both.sample(sa, box);
  both.sample(sb, box);
  const auto ra = a.result(), rb = b.result(), r = both.result();
  ASSERT_EQ(r.q.size(), ra.q.size());
  EXPECT_TRUE(std::isnan(ra.SSem.front()));  // one sample: no error
  for (std::size_t i = 0; i < r.q.size(); ++i) {
    EXPECT_NEAR(r.S[i], 0.5 * (ra.S[i] + rb.S[i]), 1e-12 * (1.0 + r.S[i]));
    EXPECT_NEAR(r.SSem[i], 0.5 * std::abs(ra.S[i] - rb.S[i]), 1e-9 * (1.0 + r.S[i]));
  }
}

TEST(StructureFactor, RejectsBadOptionsAndInputs) {
  StructureFactorOptions o;
  o.qMax = -1.0;
  EXPECT_THROW(StructureFactor{o}, std::invalid_argument);
  o = {};
  o.assignmentOrder = 5;
  EXPECT_THROW(StructureFactor{o}, std::invalid_argument);
  StructureFactor sf;
  ParticleState empty;
  EXPECT_THROW(sf.sample(empty, LeesEdwardsBox(10.0)), std::invalid_argument);
  sf.sample(idealGas(100, 10.0, 0.5, 1), LeesEdwardsBox(10.0));
  EXPECT_THROW(sf.sample(idealGas(100, 12.0, 0.5, 1), LeesEdwardsBox(12.0)), std::invalid_argument);
}

}  // namespace
}  // namespace rheoband::particle
