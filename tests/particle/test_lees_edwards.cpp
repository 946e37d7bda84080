// Lees-Edwards boundaries: images across y, the remap of crossing particles, unwrapping, and the
// linear streaming profile of a sheared system across the boundary.
#include <gtest/gtest.h>

#include <cmath>

#include "particle/box.hpp"
#include "particle/neighbor_list.hpp"
#include "particle/pair_forces.hpp"
#include "particle/shear_run.hpp"
#include "particle/simulation.hpp"

using namespace rheoband::particle;

namespace {

std::pair<double, double> forceOnFirst(ParticleState s, double strain, double rate) {
  LeesEdwardsBox box(12.0);
  box.setStrain(strain);
  NeighborList list(1.1, 0.3);
  list.build(s, box, false);
  PairBuffer buffer;
  computePairForces<SoftAttraction, false>(SoftAttraction{0.05}, {2.0, rate}, s, box, list, buffer, nullptr);
  return {s.fx[0], s.fy[0]};
}

ParticleState pair(double x0, double y0, double x1, double y1, double vx0, double vx1) {
  ParticleState s;
  s.resize(2);
  s.x = {x0, x1};
  s.y = {y0, y1};
  s.vx = {vx0, vx1};
  s.vy = {0.01, -0.02};
  s.diameter = {1.0, 1.4};
  s.species = {0, 1};
  s.id = {0, 1};
  return s;
}

}  // namespace

TEST(LeesEdwards, PairAcrossTheBoundaryFeelsTheSameForceAsInside) {
  const double length = 12.0, rate = 0.05;
  for (double strain : {0.0, 0.23, 0.49, 0.51, 0.8, 1.37, -0.3}) {
    LeesEdwardsBox box(length);
    box.setStrain(strain);
    // particle 1 just above y = 0; its image one period up sits just above particle 0
    const double wo = box.wrappedOffset();
    double x1 = 3.0 - 0.5 - wo;
    x1 -= length * std::floor(x1 / length);
    const double vx1 = -0.1;
    const auto across = forceOnFirst(pair(3.0, length - 0.4, x1, 0.35, 0.2, vx1), strain, rate);
    // the same geometry inside the box: the image of 1 at +L moves faster by rate * L
    const auto inside =
        forceOnFirst(pair(3.0, 5.0, 2.5, 5.75, 0.2, vx1 + rate * length), strain, rate);
    EXPECT_NEAR(across.first, inside.first, 1e-13) << "strain " << strain;
    EXPECT_NEAR(across.second, inside.second, 1e-13) << "strain " << strain;
    EXPECT_GT(std::abs(across.first) + std::abs(across.second), 1e-3);  // they do interact
  }
}

namespace {

// One free particle (n = 2 with the other far away) crossing the top boundary.
Simulation freeParticle(double strain, double y, double vy) {
  SystemParams p;
  p.n = 2;
  p.phi = 0.01;
  p.damping = 0.0;
  IntegratorParams ip;
  ip.dt = 0.1;
  const double length = boxLength(p);
  ParticleState s;
  s.resize(2);
  s.x = {0.3 * length, 0.8 * length};
  s.y = {y, 0.5 * length};
  s.vx = {0.01, 0.0};
  s.vy = {vy, 0.0};
  s.diameter = {1.0, 1.4};
  s.species = {0, 1};
  s.id = {0, 1};
  Simulation sim(p, ip, 0.02, s, strain);
  sim.computeForces(false);
  return sim;
}

}  // namespace

TEST(LeesEdwards, CrossingKeepsThePeculiarVelocityAndTheUnwrappedPath) {
  Simulation sim = freeParticle(0.3, 0.0, 0.5);
  const double length = sim.box().length();
  sim.mutableState().y[0] = length - 0.01;
  const double rate = sim.rate(), dt = sim.integrator().dt;
  const auto& s = sim.state();
  const double cBefore = s.vx[0] - rate * (s.y[0] - 0.5 * length);
  const double xuBefore = s.x[0] + s.unwrapX[0], yuBefore = s.y[0] + s.unwrapY[0];
  const double vxBefore = s.vx[0];
  sim.step();
  ASSERT_LT(s.y[0], 1.0);  // it crossed
  const double cAfter = s.vx[0] - rate * (s.y[0] - 0.5 * length);
  // free flight: the lab velocity is constant, so c changes only by -rate * dy
  EXPECT_NEAR(cAfter, cBefore - rate * 0.5 * dt, 1e-14);
  EXPECT_NEAR(s.vx[0], vxBefore - rate * length, 1e-14);  // remap v
  // the unwrapped path is continuous: x + unwrapX moves by vx dt
  EXPECT_NEAR(s.x[0] + s.unwrapX[0], xuBefore + vxBefore * dt, 1e-12);
  EXPECT_NEAR(s.y[0] + s.unwrapY[0], yuBefore + 0.5 * dt, 1e-12);
  // and stays the free flight of the sheared plane after the crossing: the image in the cell is
  // slower by rate * L, the particle in the plane is not (10 more steps)
  for (int k = 0; k < 10; ++k) sim.step();
  EXPECT_NEAR(s.x[0] + s.unwrapX[0], xuBefore + 11 * vxBefore * dt, 1e-11);
  EXPECT_NEAR(s.y[0] + s.unwrapY[0], yuBefore + 11 * 0.5 * dt, 1e-11);
}

TEST(LeesEdwards, UnwrappedCoordinatesDoNotDependOnTheOffsetWrapping) {
  // Strains 0.45 and 1.45 give the same wrapped offset; 0.45 and 0.55 straddle the flip.
  auto run = [](double strain) {
    Simulation sim = freeParticle(strain, 0.0, 0.5);
    sim.mutableState().y[0] = sim.box().length() - 0.2;
    for (int k = 0; k < 200; ++k) sim.step();  // y advances 10: one crossing of the top
    const auto& s = sim.state();
    return std::make_pair(s.x[0] + s.unwrapX[0], s.y[0] + s.unwrapY[0]);
  };
  const auto a = run(0.45), b = run(1.45), c = run(0.55);
  EXPECT_NEAR(a.first, b.first, 1e-9);
  EXPECT_NEAR(a.second, b.second, 1e-12);
  EXPECT_NEAR(a.second, c.second, 1e-12);
  // across the flip the path differs only through the offset at the crossing
  // (0.1 L more offset at strain 0.55): x moves by -0.1 L at the remap
  SystemParams p;
  p.n = 2;
  p.phi = 0.01;
  EXPECT_NEAR(a.first - c.first, 0.0, 0.1 * boxLength(p) + 1e-9);
}

TEST(LeesEdwards, SteadyVelocityProfileIsLinearAcrossTheBoundary) {
  SystemParams p;
  p.n = 600;
  p.phi = 0.9;  // above jamming: homogeneous flow
  p.u = 0.0;
  p.seed = 3;
  IntegratorParams ip;
  ip.dt = 0.05;
  ShearRunOptions o;
  const double rate = 0.01;
  o.stages = {{rate, 1.0, 3.0}};
  o.progress = false;
  o.sampleEvery = 20;
  constexpr int kBins = 8;
  std::vector<double> sum(kBins, 0.0), count(kBins, 0.0);
  o.hook = [&](const Simulation& sim, std::size_t) {
    const auto& s = sim.state();
    const double length = sim.box().length();
    for (std::size_t i = 0; i < s.size(); ++i) {
      const int b = std::min(kBins - 1, static_cast<int>(s.y[i] / length * kBins));
      sum[b] += s.vx[i];
      count[b] += 1;
    }
  };
  runShear(p, ip, o);
  const double length = boxLength(p);
  for (int b = 0; b < kBins; ++b) {
    const double yMid = (b + 0.5) * length / kBins;
    const double expected = rate * (yMid - 0.5 * length);
    // bins next to the boundary (b = 0 and 7) included: the profile has no kink there
    EXPECT_NEAR(sum[b] / count[b], expected, 0.08 * rate * length) << "bin " << b;
  }
}
