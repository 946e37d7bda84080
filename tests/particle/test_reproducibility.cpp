// Same scene and seed, same numbers: on every SIMD path, with 1, 2 and 13 threads, and after a
// kill and a restart from the last checkpoint. Each test runs once per path; a path this CPU
// lacks is reported as skipped.
#include <gtest/gtest.h>

#include <filesystem>

#include <omp.h>

#include "particle/initial_state.hpp"
#include "particle/shear_run.hpp"
#include "particle/simd_path.hpp"
#include "tests/particle/simd_path_test.hpp"
#include "particle/simulation.hpp"
#include "particle/threads.hpp"

using namespace rheoband::particle;

namespace {

SystemParams system() {
  SystemParams p;
  p.n = 800;
  p.phi = 0.78;
  p.u = 0.05;
  p.damping = 1.0;
  p.seed = 5;
  p.relaxSteps = 200;
  return p;
}

ShearRunOptions options() {
  ShearRunOptions o;
  o.stages = {{0.01, 0.2, 0.5}, {0.004, 0.0, 0.2}};  // a two-rate ramp
  o.progress = false;
  o.sampleEvery = 25;
  return o;
}

void expectIdentical(const ShearRunResult& a, const ShearRunResult& b) {
  ASSERT_EQ(a.finalState.size(), b.finalState.size());
  for (std::size_t i = 0; i < a.finalState.size(); ++i) {
    ASSERT_EQ(a.finalState.x[i], b.finalState.x[i]) << i;
    ASSERT_EQ(a.finalState.y[i], b.finalState.y[i]) << i;
    ASSERT_EQ(a.finalState.vx[i], b.finalState.vx[i]) << i;
    ASSERT_EQ(a.finalState.vy[i], b.finalState.vy[i]) << i;
  }
  ASSERT_EQ(a.series.size(), b.series.size());
  for (std::size_t k = 0; k < a.series.values.size(); ++k) {
    EXPECT_EQ(a.series.values[k], b.series.values[k]) << a.series.names[k];
  }
  for (std::size_t s = 0; s < a.stages.size(); ++s) {
    EXPECT_EQ(a.stages[s].means.at("stress_xy").mean, b.stages[s].means.at("stress_xy").mean);
  }
}

using Reproducibility = OnSimdPathTest;

}  // namespace

// The run of a path equals that of the scalar path, the reference of the kernels.
TEST_P(Reproducibility, EveryPathGivesTheScalarPathsRun) {
  IntegratorParams ip;
  const auto here = runShear(system(), ip, options());
  setEngineSimdPath(SimdPath::kScalar);
  const auto scalar = runShear(system(), ip, options());
  expectIdentical(scalar, here);
}

TEST_P(Reproducibility, OneTwoAndThirteenThreadsGiveIdenticalRuns) {
  IntegratorParams ip;
  threadGrain() = 1;  // thread even this small system
  omp_set_num_threads(1);
  const auto one = runShear(system(), ip, options());
  omp_set_num_threads(2);
  const auto two = runShear(system(), ip, options());
  // thirteen (about a row of cells each): a particle gets pairs from several earlier threads
  omp_set_num_threads(13);
  const auto many = runShear(system(), ip, options());
  omp_set_num_threads(2);
  threadGrain() = 8192;
  expectIdentical(one, two);
  expectIdentical(one, many);
}

TEST_P(Reproducibility, ARunKilledAndRestartedEndsIdentical) {
  IntegratorParams ip;
  const auto dir = std::filesystem::temp_directory_path() /
                   (std::string("rheoband_restart_test_") + simdPathName(GetParam()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto full = runShear(system(), ip, options());

  ShearRunOptions killed = options();
  killed.checkpointPath = (dir / "checkpoint.bin").string();
  killed.checkpointEverySteps = 700;
  killed.checkpointSeconds = 1e9;
  killed.scene = "test scene";
  killed.stopAfterSteps = 2950;  // in the first stage; the last checkpoint is at step 2800
  const auto partial = runShear(system(), ip, killed);
  ASSERT_TRUE(partial.stopped);
  ASSERT_TRUE(std::filesystem::exists(killed.checkpointPath));

  ShearRunOptions resume = killed;
  resume.stopAfterSteps = 0;
  const auto resumed = runShear(system(), ip, resume);
  EXPECT_TRUE(resumed.resumed);
  expectIdentical(full, resumed);
  EXPECT_FALSE(std::filesystem::exists(killed.checkpointPath));  // removed at the end

  // killed mid-ramp, in the second stage (stage 1 has 3500 steps; last checkpoint at 4200)
  ShearRunOptions midRamp = killed;
  midRamp.stopAfterSteps = 4600;
  ASSERT_TRUE(runShear(system(), ip, midRamp).stopped);
  midRamp.stopAfterSteps = 0;
  const auto resumedRamp = runShear(system(), ip, midRamp);
  EXPECT_TRUE(resumedRamp.resumed);
  expectIdentical(full, resumedRamp);

  // a checkpoint of another scene is refused, not silently used
  killed.stopAfterSteps = 800;
  runShear(system(), ip, killed);
  ShearRunOptions other = killed;
  other.scene = "another scene";
  EXPECT_THROW(runShear(system(), ip, other), std::invalid_argument);
  std::filesystem::remove_all(dir);
}

// advance() keeps the state stale between its steps and defers each closing half kick to the
// next drift. Sampled steps take none of that path: the generic kernel on the state, the kick
// applied at once. A run of sampled steps only and one of advance() chunks (ended by single
// steps of either kind) agree bit for bit. Fails if the deferred kick, the records or the force
// buffer drift from the state's arrays.
TEST_P(Reproducibility, AdvanceGivesTheBitsOfSingleSteps) {
  const SystemParams p = system();
  IntegratorParams ip;
  ParticleState start = relaxedState(p, ip);
  Simulation bySteps(p, ip, 0.01, start), byAdvance(p, ip, 0.01, start);
  for (Simulation* sim : {&bySteps, &byAdvance}) {
    sim->setAffineVelocities();
    sim->computeForces(false);
  }
  const long long chunks[] = {1, 7, 300, 2, 1100};  // across a list build and a reorder (1000)
  for (const long long chunk : chunks) {
    for (long long k = 0; k < chunk; ++k) bySteps.step(true);
    byAdvance.advance(chunk - 1);
    byAdvance.step(chunk % 2 == 0);
  }
  for (long long k = 0; k < 50; ++k) bySteps.step(true);
  byAdvance.advance(50);  // its state as brought up to date at the end
  ASSERT_GT(bySteps.neighborList().builds(), 2);
  const ParticleState& a = bySteps.state();
  const ParticleState& b = byAdvance.state();
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a.id[i], b.id[i]) << i;
    ASSERT_EQ(a.x[i], b.x[i]) << i;
    ASSERT_EQ(a.y[i], b.y[i]) << i;
    ASSERT_EQ(a.vx[i], b.vx[i]) << i;
    ASSERT_EQ(a.vy[i], b.vy[i]) << i;
    ASSERT_EQ(a.fx[i], b.fx[i]) << i;
    ASSERT_EQ(a.fy[i], b.fy[i]) << i;
    ASSERT_EQ(a.unwrapX[i], b.unwrapX[i]) << i;
  }
}

RHEOBAND_ON_EVERY_SIMD_PATH(Reproducibility);
