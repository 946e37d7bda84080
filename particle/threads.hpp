#pragma once
// How many threads the engine's loops use: small systems run on one thread, because starting
// threads costs about a microsecond per pass (and far more when the cores are shared) while a
// step of a few thousand particles takes tens of microseconds. The count is capped by OpenMP's
// (omp_set_num_threads, OMP_NUM_THREADS); the loops run on the caller's ThreadTeam
// (thread_team.hpp). Results do not depend on the thread count.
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
