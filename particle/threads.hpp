#pragma once
// Threads for the engine's loops: small systems run on one thread, because a parallel region
// costs microseconds (and far more when the cores are shared) while a step of a few thousand
// particles takes tens of microseconds. Results do not depend on the thread count.
#include <algorithm>
#include <atomic>
#include <cstddef>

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

}  // namespace rheoband::particle
