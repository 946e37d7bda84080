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

// Idle OpenMP threads should sleep, not spin: on a 2-core machine a spinning idle thread
// steals the core that the other rate of a flow curve (or another program) is using. libgomp
// reads OMP_WAIT_POLICY once, before main, so a program that wants passive waiting sets it and
// restarts itself; a user's own setting is kept. Call first thing in main.
inline void ensurePassiveOpenMPWaiting(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr) return;
  setenv("OMP_WAIT_POLICY", "passive", 1);
  char self[4096];
  const ssize_t length = readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (length <= 0) return;
  self[length] = '\0';
  execv(self, argv);  // returns only on failure: then run on with spinning threads
}

}  // namespace rheoband::particle
