#include "particle/simd_path.hpp"

#include <atomic>
#include <cstdlib>

namespace rheoband::particle {

namespace {

// -1: not chosen yet
std::atomic<int>& chosenPath() {
  static std::atomic<int> path{-1};
  return path;
}

}  // namespace

const char* simdPathName(SimdPath path) {
  switch (path) {
    case SimdPath::kScalar:
      return "scalar";
    case SimdPath::kAvx2:
      return "avx2";
    case SimdPath::kAvx512:
      return "avx512";
  }
  return "scalar";
}

bool cpuRunsSimdPath(SimdPath path) {
  // libgcc's cpu model checks the OS-enabled register state (XCR0) besides the cpuid bits
  __builtin_cpu_init();
  switch (path) {
    case SimdPath::kScalar:
      return true;
    case SimdPath::kAvx2:
      return __builtin_cpu_supports("avx2") != 0;
    case SimdPath::kAvx512:  // the kernels use 256-bit masked forms too (VL) and AVX2's
      return __builtin_cpu_supports("avx512f") != 0 && __builtin_cpu_supports("avx512vl") != 0 &&
             __builtin_cpu_supports("avx2") != 0;
  }
  return false;
}

std::vector<SimdPath> availableSimdPaths() {
  std::vector<SimdPath> paths;
  for (const SimdPath p : {SimdPath::kScalar, SimdPath::kAvx2, SimdPath::kAvx512}) {
    if (cpuRunsSimdPath(p)) paths.push_back(p);
  }
  return paths;
}

SimdPath parseSimdPath(const std::string& name) {
  for (const SimdPath p : {SimdPath::kScalar, SimdPath::kAvx2, SimdPath::kAvx512}) {
    if (name == simdPathName(p)) return p;
  }
  throw SimdPathError("RHEOBAND_SIMD=" + name + " is not a SIMD path; allowed: scalar, avx2, avx512");
}

void setEngineSimdPath(SimdPath path) {
  if (!cpuRunsSimdPath(path)) {
    throw SimdPathError(std::string("RHEOBAND_SIMD=") + simdPathName(path) +
                        ": this CPU lacks the instructions of that path; it runs " +
                        simdPathName(availableSimdPaths().back()) + " and the narrower ones");
  }
  chosenPath().store(static_cast<int>(path));
}

SimdPath engineSimdPath() {
  const int chosen = chosenPath().load();
  if (chosen >= 0) return static_cast<SimdPath>(chosen);
  const char* forced = std::getenv("RHEOBAND_SIMD");
  const SimdPath path = forced != nullptr && *forced != '\0' ? parseSimdPath(forced)
                                                             : availableSimdPaths().back();
  setEngineSimdPath(path);
  return path;
}

}  // namespace rheoband::particle
