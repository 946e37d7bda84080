#pragma once
// Steady state judged from the data. The start of the stationary part of a series is found
// with MSER-5 (White 1997: truncate where the marginal standard error of the remaining batch
// means is smallest); the remaining window is then tested for a drift by comparing the means of
// its two halves with their block errors.
#include <cstddef>
#include <vector>

#include "particle/shear_run.hpp"
#include "particle/system_params.hpp"

namespace rheoband::coupling {

struct SteadyState {
  std::size_t start;    // first sample of the stationary window
  double driftSigma;    // |mean(first half) - mean(second half)| / combined standard error
  bool stationary;      // driftSigma < 3
};

SteadyState detectSteadyState(const std::vector<double>& series, std::size_t earliest);

// The stationary part of a one-stage steady-shear run: the judgement above on its stress_xy
// series (never earlier than the stage's measurement window), and the means with block errors of
// every series over that window. flowcurve, surface and shear report the same numbers.
struct SteadyWindow {
  particle::StageResult stage;  // means over the stationary window; steps and timings of the run
  SteadyState judgement;
  double startStrain = 0.0;     // strain at the first sample of the stationary window
};

SteadyWindow steadyWindow(const particle::ShearRunResult& run, int blocks, double rate,
                          const particle::SystemParams& system);

}  // namespace rheoband::coupling
