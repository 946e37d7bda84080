// The pair potential and damping against eqs. (1) and (2) of the paper, written out here
// independently; F = -dU/dr by central finite differences.
#include <gtest/gtest.h>

#include <cmath>

#include "particle/box.hpp"
#include "particle/neighbor_list.hpp"
#include "particle/pair_forces.hpp"
#include "particle/potential.hpp"

using namespace rheoband::particle;

namespace {

// Eq. (1) with epsilon = 1, as printed in the paper.
double paperV(double r, double d, double u) {
  const double x = r / d;
  if (x < 1 + u) return std::pow(1 - x, 2) - 2 * u * u;
  if (x < 1 + 2 * u) return -std::pow(1 + 2 * u - x, 2);
  return 0.0;
}

// -dV/dr of eq. (1) differentiated by hand.
double paperF(double r, double d, double u) {
  const double x = r / d;
  if (x < 1 + u) return 2 * (1 - x) / d;
  if (x < 1 + 2 * u) return -2 * (1 + 2 * u - x) / d;
  return 0.0;
}

void expectRelNear(double a, double b, double rel) {
  EXPECT_LE(std::abs(a - b), rel * std::max(std::abs(b), 1e-300)) << a << " vs " << b;
}

}  // namespace

TEST(Potential, MatchesEquationOneOnEveryBranchAndAtTheKinks) {
  for (double u : {2e-4, 0.02, 0.05}) {
    const SoftAttraction pot{u};
    for (double d : {1.0, 1.2, 1.4}) {
      for (double x : {0.5, 0.9, 0.999, 1.0, 1.0 + 0.5 * u, 1.0 + u, 1.0 + 1.5 * u,
                       1.0 + 1.999 * u}) {
        const double r = x * d;
        const double xr = r / d;
        if (std::abs(paperV(r, d, u)) > 0) expectRelNear(pot.energy(xr), paperV(r, d, u), 1e-12);
        if (std::abs(paperF(r, d, u)) > 0) expectRelNear(pot.force(xr, 1.0 / d), paperF(r, d, u), 1e-12);
      }
      // Continuity at the kink 1 + u and the values there: V = -u^2, F = -2u/d.
      expectRelNear(pot.energy(1 + u), -u * u, 1e-9);
      expectRelNear(pot.force(1 + u, 1 / d), -2 * u / d, 1e-9);
      expectRelNear(pot.energy(std::nextafter(1 + u, 0.0)), -u * u, 1e-9);
      // At contact: V = -2u^2, F = 0; at the cutoff both vanish.
      expectRelNear(pot.energy(1.0), -2 * u * u, 1e-12);
      EXPECT_EQ(pot.force(1.0, 1 / d), 0.0);
      EXPECT_NEAR(pot.energy(1 + 2 * u), 0.0, 1e-15);
      EXPECT_NEAR(pot.force(1 + 2 * u, 1 / d), 0.0, 1e-14);
    }
  }
}

TEST(Potential, HarmonicRepulsionIsTheZeroAttractionLimit) {
  const HarmonicRepulsion rep;
  for (double x : {0.3, 0.8, 0.99}) {
    EXPECT_DOUBLE_EQ(rep.energy(x), paperV(x, 1.0, 0.0));
    EXPECT_DOUBLE_EQ(rep.force(x, 1.0 / 1.4), paperF(1.4 * x, 1.4, 0.0));
  }
  EXPECT_EQ(rep.cutoff(), 1.0);
}

TEST(Potential, ForceIsMinusTheDerivativeOfTheEnergy) {
  const double u = 0.05;
  const SoftAttraction pot{u};
  const double d = 1.2;
  for (double x : {0.7, 0.95, 1.02, 1.07, 1.09}) {  // away from the kinks
    const double h = 1e-6;
    const double r = x * d;
    const double dVdr = (pot.energy((r + h) / d) - pot.energy((r - h) / d)) / (2 * h);
    EXPECT_NEAR(pot.force(x, 1 / d), -dVdr, 1e-8);
  }
}

namespace {

// Two particles in a large box; returns the force on particle 0 from the full engine loop.
std::pair<double, double> pairForce(double r, double d0, double d1, double u, double b,
                                    double vRel) {
  ParticleState s;
  s.resize(2);
  s.x = {20.0, 20.0 - r * 0.6};
  s.y = {20.0, 20.0 - r * 0.8};
  s.diameter = {d0, d1};
  s.species = {static_cast<std::uint8_t>(d0 > 1.0), static_cast<std::uint8_t>(d1 > 1.0)};
  s.id = {0, 1};
  s.vx = {vRel * 0.6, 0.0};
  s.vy = {vRel * 0.8, 0.0};
  LeesEdwardsBox box(40.0);
  NeighborList list(1 + 2 * u, 0.3);
  list.build(s, box, false);
  const ForceParams fp{b, 0.0, 1.4};
  PairSums sums;
  sums.resize(2);
  computePairForces<SoftAttraction, true>(SoftAttraction{u}, fp, s, box, list, &sums);
  return {s.fx[0], s.fy[0]};
}

}  // namespace

TEST(PairLoop, ConservativePlusDampingMatchesEquationsOneAndTwo) {
  const double u = 0.05, b = 2.0, d = 1.2;
  for (double x : {0.9, 0.99, 1.03, 1.08}) {
    for (double vRel : {0.0, 0.1, -0.3}) {
      const auto [fx, fy] = pairForce(x * d, 1.0, 1.4, u, b, vRel);
      // Eq. (2): -b [(v_i - v_j) . r_hat] r_hat, only for overlapping pairs (r < d_ij).
      const double along = paperF(x * d, d, u) - (x < 1 ? b * vRel : 0.0);
      EXPECT_NEAR(fx, along * 0.6, 1e-12 * std::max(1.0, std::abs(along)));
      EXPECT_NEAR(fy, along * 0.8, 1e-12 * std::max(1.0, std::abs(along)));
    }
  }
}

TEST(PairLoop, VirialOfAKnownConfiguration) {
  // Two overlapping disks at rest along x: sum r_x F_x = r * F (one pair, counted once).
  ParticleState s;
  s.resize(2);
  s.x = {10.0, 10.9};
  s.y = {10.0, 10.0};
  s.diameter = {1.0, 1.0};
  s.id = {0, 1};
  LeesEdwardsBox box(20.0);
  NeighborList list(1.0, 0.3);
  list.build(s, box, false);
  PairSums sums;
  sums.resize(2);
  computePairForces<HarmonicRepulsion, true>(HarmonicRepulsion{}, {0.0, 0.0, 1.4}, s, box, list, &sums);
  const double force = 2 * (1 - 0.9);
  EXPECT_NEAR(sums.virialXX[0] + sums.virialXX[1], 0.9 * force, 1e-14);
  EXPECT_NEAR(sums.virialXY[0] + sums.virialXY[1], 0.0, 1e-15);
  EXPECT_NEAR(sums.energy[0] + sums.energy[1], 0.01, 1e-15);
  EXPECT_DOUBLE_EQ(sums.repulsive[0] + sums.repulsive[1], 1.0);
}
