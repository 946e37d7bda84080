#pragma once
// Parameters of the particle model and of the integrator, in reduced units
// (epsilon = 1, small diameter d = 1, mass m = 1).
#include <cstdint>

namespace rheoband::particle {

struct SystemParams {
  long long n = 1000;        // particles: (n + 1) / 2 small, n / 2 large
  double phi = 0.75;         // area fraction sum(pi R^2) / L^2
  double u = 0.0;            // attraction range and strength, eq. (1)
  double damping = 2.0;      // b of eq. (2), acts on overlapping pairs only
  double sizeRatio = 1.4;    // large / small diameter
  std::uint64_t seed = 1;
  long long relaxSteps = 1000;  // damped harmonic relaxation of the random start
};

struct IntegratorParams {
  double dt = 0.02;
  double skin = 0.3;   // Verlet-list skin, in units of the small diameter
  int threads = 0;     // 0: OpenMP default
};

long long smallCount(const SystemParams& p);
double boxLength(const SystemParams& p);

// Largest allowed velocity-Verlet step: min(1/4, 1/(4 b)) (see system_params.cpp).
double timeStepLimit(const SystemParams& p);

// Throws std::invalid_argument naming the scene key for inconsistent parameters
// (the ranges of single keys are checked where the scene is read).
void validate(const SystemParams& p, const IntegratorParams& ip);

}  // namespace rheoband::particle
