#pragma once
// Reads the particle sections of a scene (system, integrator, shear, output) with their ranges.
#include <vector>

#include "coupling/scene.hpp"
#include "particle/shear_run.hpp"
#include "particle/system_params.hpp"

namespace rheoband::coupling {

struct ParticleScene {
  particle::SystemParams system;
  particle::IntegratorParams integrator;
  std::vector<double> rates;  // shear.rate, or shear.rates
  double transientStrain = 2.0;
  double measureStrain = 6.0;
  long long sampleEvery = 0;
  int blocks = 10;
  long long checkpointEverySteps = 0;
  double checkpointSeconds = 60.0;
  bool progress = true;
};

// `ratesAllowed`: whether shear.rates (a list) may replace shear.rate.
ParticleScene readParticleScene(const Scene& scene, bool ratesAllowed);

// Run options for one stage per rate (each from a fresh state when used by a flow curve).
particle::ShearRunOptions shearOptions(const ParticleScene& ps, double rate);

}  // namespace rheoband::coupling
