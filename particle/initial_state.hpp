#pragma once
// The initial state from a seed: uniform random positions (small disks first in id order), then
// a damped relaxation with harmonic repulsion only (b, or 1 when b = 0) that removes the large
// overlaps of the random start, then zero velocities. The shear run then imposes the affine
// profile v_x = rate (y - L/2): starting from rest would leave a drift and build the profile only
// by slow momentum diffusion.
#include <cstdint>

#include "particle/state.hpp"
#include "particle/system_params.hpp"

namespace rheoband::particle {

// A small, portable generator (splitmix64): same numbers on every platform and library.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)

 private:
  std::uint64_t state_;
};

ParticleState randomState(const SystemParams& system);
ParticleState relaxedState(const SystemParams& system, const IntegratorParams& integrator);

}  // namespace rheoband::particle
