// Engine speed: ns per particle-step and memory per particle at the state point
// (phi = 0.75, u = 2e-4, rate = 1e-4, dt = 0.02, b = 2), for several N and thread counts.
// Prints one JSON object per line: wall-time ns per particle-step, and CPU-time ns (a steadier
// figure on a loaded machine with one thread).
// Usage: bench_particle [N ...] [--threads 1,2] [--work particle-steps] [--warmup steps]
//                       [--u U] [--skin S] [--phi PHI] [--rate RATE] [--dt DT] [--damping B]
// (the last four for other state points, e.g. the default pipeline's large runs)
#include <sys/resource.h>
#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <omp.h>

#include "bench/particle/bench_args.hpp"
#include "particle/initial_state.hpp"
#include "particle/simd_path.hpp"
#include "particle/simulation.hpp"

using namespace rheoband::particle;

namespace {

double peakRssBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) * 1024.0;
}

// CPU seconds of the process (all threads): on a loaded machine, with one thread, a steadier
// figure than the wall time (which counts the time the process waited for the core).
double processCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The CPU's model name (/proc/cpuinfo), recorded with every figure: machines differ.
std::string cpuModel() {
  std::FILE* f = std::fopen("/proc/cpuinfo", "r");
  if (f == nullptr) return "unknown";
  char line[512];
  std::string model = "unknown";
  while (std::fgets(line, sizeof line, f) != nullptr) {
    const std::string text(line);
    if (text.rfind("model name", 0) == 0) {
      model = text.substr(text.find(':') + 2);
      model.erase(model.find_last_not_of(" \n") + 1);
      break;
    }
  }
  std::fclose(f);
  return model;
}

std::size_t stateBytes(const ParticleState& s) {
  return s.size() * (10 * sizeof(double) + sizeof(std::uint8_t) + sizeof(std::int32_t));
}

}  // namespace

int main(int argc, char** argv) {
  long long particleSteps = 40'000'000;  // per measurement, spread over the steps
  double u = 2e-4, phi = 0.75, rate = 1e-4, dt = 0.02, damping = 2.0;
  double skin = IntegratorParams{}.skin;
  long long warmupSteps = 2000;  // from the relaxed start into steady shear before timing
  BenchArgs args;
  if (!parseBenchArgs(argc, argv, "bench_particle",
                      "[N >= 2 ...] [--threads 1,2] [--work particle-steps] "
                      "[--warmup steps] [--u U] [--skin S] [--phi PHI] [--rate RATE] [--dt DT] "
                      "[--damping B]",
                      {{"--work", &particleSteps}, {"--warmup", &warmupSteps}},
                      {{"--u", &u},
                       {"--skin", &skin},
                       {"--phi", &phi},
                       {"--rate", &rate},
                       {"--dt", &dt},
                       {"--damping", &damping}},
                      args)) {
    return 2;
  }
  SimdPath path = SimdPath::kScalar;
  try {
    path = engineSimdPath();  // RHEOBAND_SIMD forces one
  } catch (const SimdPathError& e) {
    std::fprintf(stderr, "bench_particle: %s\n", e.what());
    return 2;
  }
  const std::string cpu = cpuModel();
  std::vector<long long>& sizes = args.sizes;
  const std::vector<int>& threads = args.threads;
  if (sizes.empty()) sizes = {1000, 20000, 100000, 1000000};
  for (const long long n : sizes) {
    SystemParams p = benchStatePoint(n);
    p.phi = phi;
    p.u = u;
    p.damping = damping;
    IntegratorParams ip;
    ip.dt = dt;
    ip.skin = skin;
    omp_set_num_threads(2);
    const ParticleState start = relaxedState(p, ip);
    const long long steps = std::max(200LL, particleSteps / n);
    for (const int t : threads) {
      omp_set_num_threads(t);
      Simulation sim(p, ip, rate, start);
      sim.setAffineVelocities();
      sim.computeForces(false);
      sim.advance(warmupSteps);
      const long long buildsBefore = sim.neighborList().builds();
      const double cpu0 = processCpuSeconds();
      const auto t0 = std::chrono::steady_clock::now();
      sim.advance(steps);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double cpuSeconds = processCpuSeconds() - cpu0;
      const double engineBytes =
          static_cast<double>(stateBytes(sim.state()) + sim.neighborList().memoryBytes());
      std::printf("%s\n",
                  fmt::format("{{\"cpu\": \"{}\", \"simd_path\": \"{}\", \"n\": {}, \"skin\": {}, \"threads\": {}, \"steps\": {}, \"ns_per_particle_step\": {:.2f}, \"cpu_ns_per_particle_step\": {:.2f}, "
                              "\"list_builds\": {}, \"pairs_per_particle\": {:.2f}, \"max_pairs_per_particle\": {}, "
                              "\"engine_bytes_per_particle\": {:.0f}, "
                              "\"peak_rss_bytes_per_particle\": {:.0f}}}",
                              cpu, simdPathName(path), n, skin, t, steps, wall * 1e9 / (static_cast<double>(steps) * n),
                              cpuSeconds * 1e9 / (static_cast<double>(steps) * n),
                              sim.neighborList().builds() - buildsBefore,
                              static_cast<double>(sim.neighborList().pairCount()) / n,
                              sim.neighborList().maxPairsPerParticle(), engineBytes / n,
                              peakRssBytes() / n)
                      .c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
