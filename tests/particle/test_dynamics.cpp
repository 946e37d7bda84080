// Conservation laws of the integrator: with b = 0 and no shear, the total energy is conserved
// to O(dt^2) without drift, and the total momentum to round-off (Newton's third law holds pair
// by pair in the full list because both sides compute the same pair force).
#include <gtest/gtest.h>

#include <cmath>

#include "particle/initial_state.hpp"
#include "particle/simulation.hpp"

using namespace rheoband::particle;

namespace {

struct Totals {
  double energy, px, py;
};

Totals totals(Simulation& sim) {
  sim.computeForces(true);  // same positions and velocities: only fills the pair sums
  const auto& s = sim.state();
  double kinetic = 0, px = 0, py = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    kinetic += 0.5 * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
    px += s.vx[i];
    py += s.vy[i];
  }
  return {kinetic + sim.thermo().energyPerParticle * static_cast<double>(s.size()), px, py};
}

SystemParams conservativeSystem() {
  SystemParams p;
  p.n = 400;
  p.phi = 0.82;
  p.u = 0.05;
  p.damping = 0.0;
  p.seed = 7;
  p.relaxSteps = 400;
  return p;
}

ParticleState thermalStart(const SystemParams& p, const IntegratorParams& ip) {
  ParticleState s = relaxedState(p, ip);
  SplitMix64 rng(99);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.vx[i] = 0.05 * (rng.uniform() - 0.5);
    s.vy[i] = 0.05 * (rng.uniform() - 0.5);
  }
  return s;
}

// Mean |E(t) - E(0)| over a fixed time span (the largest deviation is too noisy a measure of
// the O(dt^2) shadow-energy offset), and the drift (mean of the last tenth minus the mean of
// the first tenth).
std::pair<double, double> energyError(double dt, double span) {
  const SystemParams p = conservativeSystem();
  IntegratorParams ip;
  ip.dt = 0.01;
  ParticleState start = thermalStart(p, ip);
  ip.dt = dt;
  Simulation sim(p, ip, 0.0, start);
  sim.computeForces(false);
  const double e0 = totals(sim).energy;
  const auto steps = static_cast<long long>(std::llround(span / dt));
  double meanAbs = 0, early = 0, late = 0;
  long long nEarly = 0, nLate = 0, samples = 0;
  for (long long k = 1; k <= steps; ++k) {
    sim.step(false);
    if (k % 10 != 0) continue;
    const double e = totals(sim).energy;
    meanAbs += std::abs(e - e0);
    ++samples;
    if (k <= steps / 10) {
      early += e;
      ++nEarly;
    }
    if (k > steps - steps / 10) {
      late += e;
      ++nLate;
    }
  }
  return {meanAbs / samples, late / nLate - early / nEarly};
}

}  // namespace

TEST(Dynamics, EnergyIsConservedToSecondOrderInDtWithoutDrift) {
  const double span = 40.0;
  const auto [err1, drift1] = energyError(0.01, span);
  const auto [err2, drift2] = energyError(0.005, span);
    std::printf("b=0: mean|E-E0| = %.3e (dt 0.01, %lld steps), %.3e (dt 0.005, %lld steps); "
              "drift %.2e / %.2e\n",
              err1, static_cast<long long>(span / 0.01), err2,
              static_cast<long long>(span / 0.005), drift1, drift2);
  const double order = std::log2(err1 / err2);
  EXPECT_GT(order, 1.7) << "error ratio " << err1 / err2;
  EXPECT_LT(order, 2.3) << "error ratio " << err1 / err2;
  // no systematic drift beyond the O(dt^2) fluctuation
  EXPECT_LT(std::abs(drift2), err2);
}

TEST(Dynamics, MomentumIsConservedToRoundOff) {
  const SystemParams p = conservativeSystem();
  IntegratorParams ip;
  ip.dt = 0.02;
  Simulation sim(p, ip, 0.0, thermalStart(p, ip));
  sim.computeForces(false);
  const Totals t0 = totals(sim);
  for (int k = 0; k < 2000; ++k) sim.step(false);
  const Totals t1 = totals(sim);
  // |p| ~ sqrt(N) * 0.015: round-off of N additions of O(0.05) numbers is ~1e-14
  EXPECT_NEAR(t1.px, t0.px, 1e-12);
  EXPECT_NEAR(t1.py, t0.py, 1e-12);
}

TEST(Dynamics, DampingOnlyRemovesEnergy) {
  SystemParams p = conservativeSystem();
  p.damping = 2.0;
  IntegratorParams ip;
  ip.dt = 0.02;
  Simulation sim(p, ip, 0.0, thermalStart(p, ip));
  sim.computeForces(false);
  double previous = totals(sim).energy;
  for (int block = 0; block < 20; ++block) {
    for (int k = 0; k < 50; ++k) sim.step(false);
    const double e = totals(sim).energy;
    EXPECT_LT(e, previous + 1e-9);
    previous = e;
  }
}

#include <filesystem>

#include "particle/h5md_writer.hpp"
#include "particle/shear_run.hpp"

TEST(Dynamics, ABlowUpStopsWithTheStepAndTheParticleAndKeepsTheSeries) {
  SystemParams p;
  p.n = 2;
  p.phi = 0.05;
  p.damping = 0.0;
  IntegratorParams ip;
  ip.dt = 0.1;
  const double length = boxLength(p);
  ParticleState s;
  s.resize(2);
  s.x = {0.5 * length - 3.0, 0.5 * length + 3.0};
  s.y = {0.5 * length, 0.5 * length};
  s.vx = {3.0, -3.0};  // head-on, far faster than the contact can stop: KE 9 vs V(0) = 1
  s.diameter = {1.0, 1.4};
  s.species = {0, 1};
  s.id = {0, 1};
  ShearRunOptions o;
  o.stages = {{1e-3, 0.0, 1.0}};
  o.sampleEvery = 1;
  o.progress = false;
  o.initialState = &s;
  const auto path = (std::filesystem::temp_directory_path() / "rheoband_blowup.h5").string();
  std::filesystem::remove(path);
  o.h5mdPath = path;
  try {
    runShear(p, ip, o);
    FAIL() << "no blow-up";
  } catch (const BlowUp& e) {
    // contact after (6 - 1.2) / 0.6 = 8 steps, then r / d_ij < 0.1 within about 2 more
    EXPECT_GE(e.step, 8);
    EXPECT_LE(e.step, 11);
    EXPECT_TRUE(e.particleId == 0 || e.particleId == 1);
    const auto stress = readH5mdObservable(path, "stress_xy");
    EXPECT_EQ(static_cast<long long>(stress.size()), e.step - 1);  // every step before it
  }
  std::filesystem::remove(path);
}

#include <omp.h>

#include <string>

#include "particle/threads.hpp"

// advance() runs its steps on the thread team a pass per step; where a step breaks down it must
// stop as single steps do: the same step, particle and message, on one thread and on two.
namespace {
struct Outcome {
  long long step = -1, particleId = -2;
  std::string what;
};
Outcome blowUpOf(bool advance, double speed, double dt) {
  SystemParams p;
  p.n = 2;
  p.phi = 0.05;
  p.damping = 0.0;
  IntegratorParams ip;
  ip.dt = dt;
  ip.skin = 5.0;  // no list check during the approach: the breakdown is met inside the team run
  const double length = boxLength(p);
  ParticleState s;
  s.resize(2);
  s.x = {0.5 * length - 1.5, 0.5 * length + 1.5};
  s.y = {0.5 * length, 0.5 * length};
  s.vx = {speed, -speed};
  s.diameter = {1.0, 1.4};
  s.species = {0, 1};
  s.id = {0, 1};
  Simulation sim(p, ip, 1e-3, s);
  sim.computeForces(false);
  Outcome o;
  try {
    if (advance) {
      sim.advance(100);
    } else {
      for (int k = 0; k < 100; ++k) sim.step(false);
    }
  } catch (const BlowUp& e) {
    o = {e.step, e.particleId, e.what()};
  }
  return o;
}
}  // namespace

TEST(Dynamics, ABlowUpInsideAdvanceStopsWhereSingleStepsStop) {
  for (const int threads : {1, 2}) {
    threadGrain() = 1;  // two particles, one per thread
    omp_set_num_threads(threads);
    // head-on at speed 3: contact after (3 - 1.2) / 0.6 = 3 steps, r / d_ij < 0.1 soon after
    const Outcome overlapBySteps = blowUpOf(false, 3.0, 0.1);
    const Outcome overlapByAdvance = blowUpOf(true, 3.0, 0.1);
    // speed 1e3 with dt 0.1: a particle moves 100 per step, more than half the box (L ~ 7.6)
    const Outcome escapeBySteps = blowUpOf(false, 1e3, 0.1);
    const Outcome escapeByAdvance = blowUpOf(true, 1e3, 0.1);
    threadGrain() = 8192;
    omp_set_num_threads(2);
    EXPECT_GE(overlapBySteps.step, 3) << threads;
    EXPECT_NE(overlapBySteps.what.find("overlap"), std::string::npos) << overlapBySteps.what;
    EXPECT_EQ(overlapByAdvance.step, overlapBySteps.step) << threads;
    EXPECT_EQ(overlapByAdvance.particleId, overlapBySteps.particleId) << threads;
    EXPECT_EQ(overlapByAdvance.what, overlapBySteps.what) << threads;
    EXPECT_EQ(escapeBySteps.step, 1) << escapeBySteps.what;
    EXPECT_NE(escapeBySteps.what.find("half a box"), std::string::npos) << escapeBySteps.what;
    EXPECT_EQ(escapeByAdvance.step, escapeBySteps.step) << threads;
    EXPECT_EQ(escapeByAdvance.particleId, escapeBySteps.particleId) << threads;
    EXPECT_EQ(escapeByAdvance.what, escapeBySteps.what) << threads;
  }
}
