#pragma once
// The particle data model: structure of arrays, positions wrapped into the Lees-Edwards cell,
// lab-frame velocities (the streaming profile included), and per-particle unwrapping shifts so
// that observables can follow particles across the boundaries: (x + unwrapX, y + unwrapY) is the
// particle's path in the unbounded sheared plane, continuous, with velocity v + n rate L x_hat
// after n net upward crossings (its image in the cell is slower by the jump).
#include <cstdint>
#include <vector>

namespace rheoband::particle {

struct ParticleState {
  std::vector<double> x, y;            // wrapped into [0, L)
  std::vector<double> vx, vy;          // lab frame
  std::vector<double> fx, fy;          // total force of the last evaluation
  std::vector<double> unwrapX, unwrapY;  // x + unwrapX, y + unwrapY: position in the sheared plane
  std::vector<double> diameter;
  std::vector<std::uint8_t> species;   // 0 = small, 1 = large
  std::vector<std::int32_t> id;        // stable identity; arrays are reordered for locality

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n) {
    for (auto* a : {&x, &y, &vx, &vy, &fx, &fy, &unwrapX, &unwrapY, &diameter}) a->assign(n, 0.0);
    species.assign(n, 0);
    id.assign(n, 0);
  }
};

}  // namespace rheoband::particle
