// Neighbour-list build speed: ns per particle for one build (cells and pairs, no reorder) of a
// sheared state at the state point (phi = 0.75, u = 2e-4, rate = 1e-4, dt = 0.02),
// for several N and thread counts. The state is taken after `--warmup` steps of shear; the
// build is then repeated on it. Prints one JSON object per line.
// Usage: bench_list_build [N ...] [--threads 1,2] [--builds B] [--warmup steps]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <omp.h>

#include "bench/particle/bench_args.hpp"
#include "particle/initial_state.hpp"
#include "particle/simulation.hpp"

using namespace rheoband::particle;

int main(int argc, char** argv) {
  long long builds = 0;  // 0: about 2e7 particles' worth
  long long warmupSteps = 500;
  BenchArgs args;
  if (!parseBenchArgs(argc, argv, "bench_list_build",
                      "[N >= 2 ...] [--threads 1,2] [--builds B] [--warmup steps]",
                      {{"--builds", &builds}, {"--warmup", &warmupSteps}}, {}, args)) {
    return 2;
  }
  std::vector<long long>& sizes = args.sizes;
  const std::vector<int>& threads = args.threads;
  if (sizes.empty()) sizes = {20000, 1000000};
  for (const long long n : sizes) {
    const SystemParams p = benchStatePoint(n);
    IntegratorParams ip;
    ip.dt = 0.02;
    omp_set_num_threads(2);
    Simulation sim(p, ip, 1e-4, relaxedState(p, ip));
    sim.setAffineVelocities();
    sim.computeForces(false);
    sim.advance(warmupSteps);
    const long long repeats = builds > 0 ? builds : std::max(5LL, 20'000'000LL / n);
    for (const int t : threads) {
      omp_set_num_threads(t);
      ParticleState state = sim.state();
      NeighborList list(1.0 + 2.0 * p.u, ip.skin);
      list.build(state, sim.box(), false);  // (sizes the arrays)
      const auto t0 = std::chrono::steady_clock::now();
      for (long long k = 0; k < repeats; ++k) list.build(state, sim.box(), false);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::printf("{\"n\": %lld, \"threads\": %d, \"builds\": %lld, \"pairs_per_particle\": %.2f, "
                  "\"build_ns_per_particle\": %.1f}\n",
                  n, t, repeats, static_cast<double>(list.pairCount()) / static_cast<double>(n),
                  wall * 1e9 / (static_cast<double>(repeats) * static_cast<double>(n)));
      std::fflush(stdout);
    }
  }
  return 0;
}
