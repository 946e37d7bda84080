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
  std::vector<long long> sizes;
  std::vector<int> threads = {1, 2};
  long long builds = 0;  // 0: about 2e7 particles' worth
  long long warmupSteps = 500;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--threads" && a + 1 < argc) {
      threads = parseThreadList(argv[++a]);
    } else if (arg == "--builds" && a + 1 < argc) {
      builds = std::atoll(argv[++a]);
    } else if (arg == "--warmup" && a + 1 < argc) {
      warmupSteps = std::atoll(argv[++a]);
    } else if (long long n = 0; parseParticleCount(arg, n)) {
      sizes.push_back(n);
    } else {
      std::fprintf(stderr,
                   "bench_list_build: unknown argument '%s'; usage: bench_list_build [N >= 2 ...] "
                   "[--threads 1,2] [--builds B] [--warmup steps]\n",
                   arg.c_str());
      return 2;
    }
  }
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
