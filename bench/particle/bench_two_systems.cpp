// The two-thread ceiling of this machine for the engine's own work: two independent systems of
// N particles, each advanced on its own thread of one process (one engine thread each), against
// one system alone. The two share no data, so "together" loses only what the machine takes
// (unequal cores, shared caches and memory). Their combined throughput over the faster one alone
// bounds what one system of 2N on two threads can reach: the ceiling printed.
// Usage: bench_two_systems [N] [steps] [repetitions]   (state point of bench_particle)
// Prints one JSON object per repetition.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include <fmt/format.h>
#include <omp.h>

#include "bench/particle/bench_args.hpp"
#include "particle/initial_state.hpp"
#include "particle/simulation.hpp"

using namespace rheoband::particle;

int main(int argc, char** argv) {
  const long long n = argc > 1 ? std::atoll(argv[1]) : 10000;
  const long long steps = argc > 2 ? std::atoll(argv[2]) : 4000;
  const int repetitions = argc > 3 ? std::atoi(argv[3]) : 3;
  if (n < 2 || steps < 1 || repetitions < 1 || argc > 4) {
    std::fprintf(stderr, "usage: bench_two_systems [N >= 2] [steps >= 1] [repetitions >= 1]\n");
    return 2;
  }
  const SystemParams p = benchStatePoint(n);
  IntegratorParams ip;
  ip.dt = 0.02;
  omp_set_num_threads(1);
  const ParticleState start = relaxedState(p, ip);
  // ns per particle-step of one system on the calling thread, after the warmup of bench_particle
  auto run = [&](double& ns) {
    omp_set_num_threads(1);
    Simulation sim(p, ip, 1e-4, start);
    sim.setAffineVelocities();
    sim.computeForces(false);
    sim.advance(2000);
    const auto t0 = std::chrono::steady_clock::now();
    sim.advance(steps);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ns = wall * 1e9 / static_cast<double>(steps * n);
  };
  for (int rep = 0; rep < repetitions; ++rep) {
    double alone = 0.0, first = 0.0, second = 0.0;
    std::thread single([&] { run(alone); });
    single.join();
    std::thread a([&] { run(first); }), b([&] { run(second); });
    a.join();
    b.join();
    const double fastest = std::min({alone, first, second});
    const double ceiling = fastest / first + fastest / second;
    std::printf("%s\n", fmt::format("{{\"n\": {}, \"alone\": {:.2f}, \"together\": [{:.2f}, {:.2f}], "
                                    "\"ceiling_over_fastest\": {:.2f}}}",
                                    n, alone, first, second, ceiling)
                            .c_str());
    std::fflush(stdout);
  }
  return 0;
}
