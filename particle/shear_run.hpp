#pragma once
// Shear protocols: a list of stages, each at one rate with a transient strain and a
// measurement strain, each starting from the state the previous one left. One stage is a
// steady-shear run; several make a rate ramp. Thermo samples are kept as a time series; each
// stage's means carry standard errors from block averages over its measurement window.
// Checkpoints let a killed run resume and finish bit-identical to an uninterrupted one.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "particle/block_average.hpp"
#include "particle/simulation.hpp"
#include "particle/time_series.hpp"

namespace rheoband::particle {

struct ShearStage {
  double rate;
  double transientStrain;
  double measureStrain;
};

// Called at every sample step of a stage's measurement window (never changes the state).
using SampleHook = std::function<void(const Simulation&, std::size_t stage)>;

struct ShearRunOptions {
  std::vector<ShearStage> stages;
  long long sampleEvery = 0;  // steps; 0 = about 2000 samples per measurement window
  int blocks = 10;
  std::string h5mdPath;        // empty: no file
  std::string checkpointPath;  // empty: no checkpoints
  long long checkpointEverySteps = 0;  // 0: by wall time only
  double checkpointSeconds = 60.0;
  std::string scene;  // resolved scene text, stored in outputs and checked on resume
  bool progress = true;
  SampleHook hook;
  // Called once before the first step and at every sample step with the steps done since the
  // start of the protocol (a resumed run starts where it stopped); see protocolSteps.
  std::function<void(long long steps)> onSteps;
  // Start from this state (velocities kept) instead of the relaxed random start.
  const ParticleState* initialState = nullptr;
  // Test hook: stop (as if killed) after this many steps of this process; 0 = never.
  long long stopAfterSteps = 0;
};

struct StageResult {
  double rate = 0.0;
  std::map<std::string, MeanSem> means;  // keys of summary.json
  long long steps = 0;
  long long firstSample = 0, samples = 0;  // measurement window in the time series
  double wallSeconds = 0.0;
  double nsPerParticleStep = 0.0;
};

struct ShearRunResult {
  std::vector<StageResult> stages;
  TimeSeries series;
  ParticleState finalState;  // id order
  long long steps = 0;
  bool resumed = false;
  bool stopped = false;  // stopAfterSteps reached
  double wallSeconds = 0.0;
  double nsPerParticleStep = 0.0;
};

// Runs the protocol from a fresh relaxed state, or resumes from options.checkpointPath when a
// checkpoint of the same scene exists there. A blow-up writes the H5MD file with everything
// sampled so far and rethrows.
ShearRunResult runShear(const SystemParams& system, const IntegratorParams& integrator,
                        const ShearRunOptions& options);

// Steps of a protocol: per stage, its transient and measurement strains over rate x dt (at least
// one measurement step).
long long protocolSteps(const std::vector<ShearStage>& stages, double dt);

// Means and block errors of samples [first, first + count) of the series of a stage at `rate`.
StageResult summarizeWindow(const TimeSeries& series, std::size_t first, std::size_t count,
                            int blocks, double rate, const SystemParams& system);

// Names of the sampled series, in file order.
const std::vector<std::string>& thermoNames();

// State in id order (for outputs and comparisons).
ParticleState byId(const ParticleState& s);

}  // namespace rheoband::particle
