// What this machine's memory gives one core, for reading the engine's cost at large N:
// 1. a read-modify-write stream (a[i] = 0.999 a[i] + b[i]) over arrays of growing size, which
//    shows where the working set leaves each cache level;
// 2. over a 256 MB array, the walk orders of the engine's passes: forward (the drift), backward,
//    and backward chunk by chunk with each chunk walked forward (the force pass, which walks the
//    half list backwards in chunks of 256 particles).
// Usage: bench_memory [largest MB = 256]   (pin it: taskset -c C bench_memory)
// Prints GB/s counted as the bytes read plus the bytes written, best of three.
#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

// A compiler barrier: the passes over the data stay separate passes (GCC would otherwise be free
// to interchange the loops and move the data once).
inline void keepPass() { asm volatile("" ::: "memory"); }

double seconds(Clock::time_point from) {
  return std::chrono::duration<double>(Clock::now() - from).count();
}

// Best of three of body(), in GB/s for `bytes` moved per call.
template <class Body>
double bestRate(double bytes, Body body) {
  double best = 0.0;
  for (int r = 0; r < 3; ++r) {
    const Clock::time_point t0 = Clock::now();
    body();
    best = std::max(best, bytes / seconds(t0) / 1e9);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const long largestMb = argc > 1 ? std::atol(argv[1]) : 256;
  if (largestMb < 1 || argc > 2) {
    std::fprintf(stderr, "usage: bench_memory [largest MB >= 1]\n");
    return 2;
  }
  volatile double sink = 0.0;  // keeps the loops' results alive
  std::printf("read-modify-write stream a = 0.999 a + b, two arrays of half the size each\n");
  for (std::size_t kb = 16; kb <= static_cast<std::size_t>(largestMb) * 1024; kb *= 2) {
    const std::size_t n = kb * 1024 / 16;
    std::vector<double> a(n, 1.0), b(n, 2.0);
    // about 4 GB moved per measurement, whatever the size
    const std::size_t passes = std::max<std::size_t>(1, (std::size_t{4} << 30) / (kb * 1024));
    const double rate = bestRate(3.0 * 8.0 * static_cast<double>(n * passes), [&] {
      for (std::size_t r = 0; r < passes; ++r) {
        for (std::size_t i = 0; i < n; ++i) a[i] = 0.999 * a[i] + b[i];
        keepPass();
      }
    });
    sink = sink + a[n / 2];
    std::printf("  %8zu KB: %6.1f GB/s\n", kb, rate);
  }
  const std::size_t n = static_cast<std::size_t>(largestMb) * 1024 * 1024 / 8;
  std::vector<double> a(n, 1.0);
  const double bytes = 2.0 * 8.0 * static_cast<double>(n);
  std::printf("walk orders over %ld MB (a = 0.999 a + 1):\n", largestMb);
  std::printf("  forward:  %6.1f GB/s\n", bestRate(bytes, [&] {
                for (std::size_t i = 0; i < n; ++i) a[i] = 0.999 * a[i] + 1.0;
              }));
  std::printf("  backward: %6.1f GB/s\n", bestRate(bytes, [&] {
                for (std::size_t i = n; i-- > 0;) a[i] = 0.999 * a[i] + 1.0;
              }));
  for (std::size_t chunkBytes : {2048, 8192, 32768, 131072, 524288}) {
    const std::size_t chunk = chunkBytes / 8;
    const double rate = bestRate(bytes, [&] {
      for (std::size_t c = n / chunk; c-- > 0;) {
        for (std::size_t i = c * chunk; i < (c + 1) * chunk; ++i) a[i] = 0.999 * a[i] + 1.0;
        keepPass();
      }
    });
    std::printf("  backward by chunks of %6zu B, each forward: %6.1f GB/s\n", chunkBytes, rate);
  }
  sink = sink + a[n / 2];
  return sink > 0.0 ? 0 : 1;
}
