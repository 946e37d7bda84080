#include "particle/initial_state.hpp"

#include <algorithm>
#include <cmath>

#include "particle/simulation.hpp"

namespace rheoband::particle {

ParticleState randomState(const SystemParams& system) {
  const auto n = static_cast<std::size_t>(system.n);
  const auto nSmall = static_cast<std::size_t>(smallCount(system));
  const double length = boxLength(system);
  ParticleState s;
  s.resize(n);
  SplitMix64 rng(system.seed);
  for (std::size_t i = 0; i < n; ++i) {
    s.x[i] = std::min(rng.uniform() * length, std::nextafter(length, 0.0));
    s.y[i] = std::min(rng.uniform() * length, std::nextafter(length, 0.0));
    s.species[i] = i < nSmall ? 0 : 1;
    s.diameter[i] = i < nSmall ? 1.0 : system.sizeRatio;
    s.id[i] = static_cast<std::int32_t>(i);
  }
  return s;
}

ParticleState relaxedState(const SystemParams& system, const IntegratorParams& integrator) {
  SystemParams relax = system;
  relax.u = 0.0;
  relax.damping = system.damping > 0 ? system.damping : 1.0;
  // The random start has many deep overlaps: a small, always stable step for the relaxation.
  IntegratorParams relaxIntegrator = integrator;
  relaxIntegrator.dt = std::min(integrator.dt, 0.5 * timeStepLimit(relax));
  Simulation sim(relax, relaxIntegrator, 0.0, randomState(system));
  sim.setOverlapCheck(false);
  sim.computeForces(false);
  sim.advance(system.relaxSteps);
  ParticleState s = sim.state();
  std::fill(s.vx.begin(), s.vx.end(), 0.0);
  std::fill(s.vy.begin(), s.vy.end(), 0.0);
  std::fill(s.unwrapX.begin(), s.unwrapX.end(), 0.0);
  std::fill(s.unwrapY.begin(), s.unwrapY.end(), 0.0);
  return s;
}

}  // namespace rheoband::particle
