#pragma once
// Which instruction set the engine's hot kernels run on. One binary carries every path
// (simd_kernels_*.cpp, each built for its own target); the path is chosen once, at start-up,
// from cpuid: the widest the CPU offers, or the one RHEOBAND_SIMD=scalar|avx2|avx512 forces.
// Every path gives the same bits (docs/architecture.md, "SIMD paths").
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

namespace rheoband::particle {

enum class SimdPath { kScalar, kAvx2, kAvx512 };

// A forced path the CPU lacks, or an unknown name in RHEOBAND_SIMD.
class SimdPathError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

const char* simdPathName(SimdPath path);
// Whether this CPU (and its operating system's saved register state) runs the path.
bool cpuRunsSimdPath(SimdPath path);
// The paths this CPU runs, scalar first.
std::vector<SimdPath> availableSimdPaths();
// The path the engine uses: RHEOBAND_SIMD if set, else the widest available. Read once; throws
// SimdPathError for an unknown name or a path the CPU lacks.
SimdPath engineSimdPath();
// Forces the engine's path (tests, benchmarks); throws SimdPathError if the CPU lacks it.
void setEngineSimdPath(SimdPath path);
// "scalar", "avx2" or "avx512" to the path; throws SimdPathError naming what is allowed.
SimdPath parseSimdPath(const std::string& name);
inline std::ostream& operator<<(std::ostream& os, SimdPath path) { return os << simdPathName(path); }

}  // namespace rheoband::particle
