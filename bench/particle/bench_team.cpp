// What synchronising the engine's threads costs: the ThreadTeam's run (start and join) and
// barrier against an OpenMP parallel region and an OpenMP barrier, with 2 threads (or argv[1]).
// Prints microseconds per operation, the best of five batches.
//   build/release/bench/particle/bench_team [THREADS]
#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cstdlib>
#include <string>

#include "particle/thread_team.hpp"

namespace {
template <class F>
double bestMicroseconds(int operations, F&& batch) {
  double best = 1e30;
  for (int k = 0; k < 5; ++k) {
    const double start = omp_get_wtime();
    batch();
    best = std::min(best, (omp_get_wtime() - start) / operations * 1e6);
  }
  return best;
}
}  // namespace

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  if (threads < 2) {
    fmt::print(stderr, "bench_team: THREADS = {} must be at least 2\n", argc > 1 ? argv[1] : "");
    return 2;
  }
  constexpr int kRuns = 20000, kBarriers = 100000;
  auto& team = rheoband::particle::teamOfThisThread();
  const double teamRun = bestMicroseconds(kRuns, [&] {
    for (int i = 0; i < kRuns; ++i) team.run(threads, [](std::size_t) {});
  });
  const double teamBarrier = bestMicroseconds(kBarriers, [&] {
    team.run(threads, [&](std::size_t) {
      for (int i = 0; i < kBarriers; ++i) team.barrier();
    });
  });
  const double ompRegion = bestMicroseconds(kRuns, [&] {
    for (int i = 0; i < kRuns; ++i) {
#pragma omp parallel num_threads(threads)
      { asm volatile(""); }
    }
  });
  const double ompBarrier = bestMicroseconds(kBarriers, [&] {
#pragma omp parallel num_threads(threads)
    for (int i = 0; i < kBarriers; ++i) {
#pragma omp barrier
    }
  });
  const char* spin = std::getenv("GOMP_SPINCOUNT");
  fmt::print("{{\"threads\": {}, \"team_run_us\": {:.3f}, \"team_barrier_us\": {:.3f}, "
             "\"omp_region_us\": {:.3f}, \"omp_barrier_us\": {:.3f}, \"gomp_spincount\": \"{}\"}}\n",
             threads, teamRun, teamBarrier, ompRegion, ompBarrier, spin ? spin : "(default)");
  return 0;
}
