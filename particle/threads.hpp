#pragma once
// Threads for the engine's loops: small systems run on one thread, because a parallel region
// costs microseconds (and far more when the cores are shared) while a step of a few thousand
// particles takes tens of microseconds. Results do not depend on the thread count.
#include <algorithm>
#include <atomic>
#include <cstddef>

#include <unistd.h>

#include <cstdlib>

#include <omp.h>

namespace rheoband::particle {

// Particles per thread below which fewer threads are used (tests set 1 to force threading).
inline std::atomic<std::size_t>& threadGrain() {
  static std::atomic<std::size_t> grain{8192};
  return grain;
}

inline int engineThreads(std::size_t particles) {
  const int byWork = static_cast<int>(std::max<std::size_t>(1, particles / threadGrain().load()));
  return std::min(omp_get_max_threads(), byWork);
}

// Idle OpenMP threads spin only briefly (GOMP_SPINCOUNT = 30000, some tens of microseconds)
// and then sleep. Spinning forever (libgomp's default) steals the other core from the other rate
// of a flow curve or another program on a 2-core machine; sleeping at once (passive waiting)
// costs a wake-up at each of the few parallel loops of a step (measured at N = 2e4, 2 threads:
// 16.3 ns per particle-step passive, 13.2 with the short spin, 13.2 fully active). libgomp reads
// its settings once, before main, so the program sets the variable and restarts itself; a
// user's own OMP_WAIT_POLICY or GOMP_SPINCOUNT is kept. Call first thing in main.
inline void ensureShortOpenMPSpin(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr) return;
  setenv("GOMP_SPINCOUNT", "30000", 1);
  char self[4096];
  const ssize_t length = readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (length <= 0) return;
  self[length] = '\0';
  execv(self, argv);  // returns only on failure: then run on with libgomp's default
}

}  // namespace rheoband::particle
