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
  const ForceParams fp{b, 0.0};
  PairSums sums;
  sums.resize(2);
  PairBuffer buffer;
  computePairForces<SoftAttraction, true>(SoftAttraction{u}, fp, s, box, list, buffer, &sums);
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
  PairBuffer buffer;
  computePairForces<HarmonicRepulsion, true>(HarmonicRepulsion{}, {0.0, 0.0}, s, box, list, buffer, &sums);
  const double force = 2 * (1 - 0.9);
  EXPECT_NEAR(sums.virialXX[0] + sums.virialXX[1], 0.9 * force, 1e-14);
  EXPECT_NEAR(sums.virialXY[0] + sums.virialXY[1], 0.0, 1e-15);
  EXPECT_NEAR(sums.energy[0] + sums.energy[1], 0.01, 1e-15);
  EXPECT_DOUBLE_EQ(sums.repulsive[0] + sums.repulsive[1], 1.0);
}

// Many particles in a sheared box, pairs across every boundary: the engine's two-pass loop
// (half list, per-pair buffer, per-particle sums) against a brute-force sum over all pairs
// written here with eqs. (1)-(2), the minimum image and the image velocity; and the virial,
// energy and contacts of the sampled path against the same sum.
TEST(PairLoop, ManyParticlesMatchABruteForceSumOverAllPairs) {
  const double u = 0.05, b = 1.5, rate = 0.02, length = 14.0;
  const int n = 220;
  ParticleState s;
  s.resize(n);
  std::uint64_t state = 12345;
  auto uniform = [&state] {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  for (int i = 0; i < n; ++i) {
    s.x[i] = length * uniform();
    s.y[i] = length * uniform();
    s.vx[i] = 0.2 * (uniform() - 0.5);
    s.vy[i] = 0.2 * (uniform() - 0.5);
    s.species[i] = static_cast<std::uint8_t>(i % 2);
    s.diameter[i] = i % 2 == 0 ? 1.0 : 1.4;
    s.id[i] = (i * 37) % n;  // memory order != id order
  }
  for (double strain : {0.0, 0.37, 0.93}) {
    LeesEdwardsBox box(length);
    box.setStrain(strain);
    NeighborList list(1 + 2 * u, 0.3);
    list.build(s, box, false);
    PairBuffer buffer;
    PairSums sums;
    sums.resize(n);
    computePairForces<SoftAttraction, true>(SoftAttraction{u}, {b, rate}, s, box, list, buffer, &sums);
    double contacts = 0.0, energy = 0.0, virialXY = 0.0, engineContacts = 0.0, engineEnergy = 0.0,
           engineVirialXY = 0.0;
    for (int i = 0; i < n; ++i) {
      double fx = 0.0, fy = 0.0;
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        // minimum image written out: y first (the image of j one period up is shifted by the
        // offset and moves faster by rate * L), then x
        double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j], dvx = s.vx[i] - s.vx[j];
        const double wo = box.wrappedOffset();
        if (dy > length / 2) { dy -= length; dx -= wo; dvx -= rate * length; }
        if (dy < -length / 2) { dy += length; dx += wo; dvx += rate * length; }
        dx -= length * std::round(dx / length);
        const double r = std::hypot(dx, dy), d = 0.5 * (s.diameter[i] + s.diameter[j]);
        if (r >= d * (1 + 2 * u)) continue;
        const double vAlong = (dvx * dx + (s.vy[i] - s.vy[j]) * dy) / r;
        const double f = paperF(r, d, u) - (r < d ? b * vAlong : 0.0);
        fx += f * dx / r;
        fy += f * dy / r;
        if (j > i) {
          contacts += 1.0;
          energy += paperV(r, d, u);
          virialXY += dx * f * dy / r;
        }
      }
      EXPECT_NEAR(s.fx[i], fx, 1e-12) << "particle " << i << " strain " << strain;
      EXPECT_NEAR(s.fy[i], fy, 1e-12) << "particle " << i << " strain " << strain;
      engineContacts += sums.repulsive[i] + sums.attractive[i];
      engineEnergy += sums.energy[i];
      engineVirialXY += sums.virialXY[i];
    }
    EXPECT_GT(contacts, 50.0);  // the configuration is dense enough to test something
    EXPECT_NEAR(engineContacts, contacts, 1e-12);
    EXPECT_NEAR(engineEnergy, energy, 1e-10);
    EXPECT_NEAR(engineVirialXY, virialXY, 1e-10);
  }
}
