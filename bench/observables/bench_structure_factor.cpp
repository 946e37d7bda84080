// S(q) by FFT against the exact direct sum: wall time of each and the largest relative
// difference of the radially averaged S(q) up to qMax, for several grid oversamplings.
// Prints JSON. Usage:
//   bench_structure_factor [--n 20000] [--phi 0.8] [--qmax 10] [--strain 0.3] [--repeat 5]
//                          [--dump FILE]   (a LAMMPS dump; its first frame replaces the synthetic one)
// The synthetic configuration is a liquid-like binary mixture: a square lattice with random
// displacements of +-0.3 spacings, diameters 1 and 1.4, at area fraction phi.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "particle/observables/lammps_dump_reader.hpp"
#include "particle/observables/structure_factor.hpp"

using namespace rheoband::particle;

namespace {

double seconds(const std::chrono::steady_clock::time_point& a, const std::chrono::steady_clock::time_point& b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t n = 20000;
  double phi = 0.8, qMax = 10.0, strain = 0.3;
  int repeat = 5;
  std::string dump;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    const char* v = argv[i + 1];
    if (key == "--n") n = static_cast<std::size_t>(std::atoll(v));
    else if (key == "--phi") phi = std::atof(v);
    else if (key == "--qmax") qMax = std::atof(v);
    else if (key == "--strain") strain = std::atof(v);
    else if (key == "--repeat") repeat = std::atoi(v);
    else if (key == "--dump") dump = v;
    else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }
  ParticleState state;
  LeesEdwardsBox box;
  std::string source = "synthetic";
  if (!dump.empty()) {
    auto frames = readLammpsDump(dump, {1, 1});
    state = std::move(frames.front().state);
    box = frames.front().box;
    source = dump;
  } else {
    const double meanArea = 0.25 * std::numbers::pi * (1.0 + 1.96) / 2.0;
    const double length = std::sqrt(static_cast<double>(n) * meanArea / phi);
    box = LeesEdwardsBox(length);
    box.setStrain(strain);
    state.resize(n);
    const auto side = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
    const double a = length / static_cast<double>(side);
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    for (std::size_t j = 0; j < n; ++j) {
      double x = (static_cast<double>(j % side) + 0.5 + u(rng)) * a;
      double y = (static_cast<double>(j / side) + 0.5 + u(rng)) * a;
      state.x[j] = x - length * std::floor(x / length);
      state.y[j] = y - length * std::floor(y / length);
      state.species[j] = static_cast<std::uint8_t>(j % 2);
      state.diameter[j] = j % 2 == 0 ? 1.0 : 1.4;
      state.id[j] = static_cast<std::int32_t>(j);
    }
  }
  StructureFactorOptions o;
  o.qMax = qMax;
  o.method = StructureFactorMethod::kDirect;
  StructureFactor direct(o);
  auto t0 = std::chrono::steady_clock::now();
  direct.sample(state, box);
  auto t1 = std::chrono::steady_clock::now();
  const double directSeconds = seconds(t0, t1);
  const auto exact = direct.result();

  std::printf("{\n  \"source\": \"%s\", \"n\": %zu, \"length\": %.6g, \"tilt\": %.6g, \"q_max\": %g, \"bins\": %zu,\n",
              source.c_str(), state.size(), box.length(), box.wrappedOffset(), qMax, exact.q.size());
  std::printf("  \"direct_seconds\": %.4f,\n  \"fft\": [\n", directSeconds);
  const std::vector<double> oversamplings{1.0, 1.25, 1.5, 2.0, 3.0};
  for (std::size_t k = 0; k < oversamplings.size(); ++k) {
    o.method = StructureFactorMethod::kFft;
    o.oversampling = oversamplings[k];
    StructureFactor fft(o);
    // The first sample also plans the FFT and allocates the grids; a run pays that once.
    t0 = std::chrono::steady_clock::now();
    fft.sample(state, box);
    t1 = std::chrono::steady_clock::now();
    const double first = seconds(t0, t1);
    std::vector<double> times;
    for (int r = 0; r < repeat; ++r) {
      t0 = std::chrono::steady_clock::now();
      fft.sample(state, box);
      t1 = std::chrono::steady_clock::now();
      times.push_back(seconds(t0, t1));
    }
    std::sort(times.begin(), times.end());
    const double median = times.empty() ? first : times[times.size() / 2];
    const auto approx = fft.result();
    double worst = 0.0, worstQ = 0.0;
    for (std::size_t b = 0; b < approx.q.size() && b < exact.q.size(); ++b) {
      const double e = std::abs(approx.S[b] - exact.S[b]) / exact.S[b];
      if (e > worst) {
        worst = e;
        worstQ = exact.q[b];
      }
    }
    std::printf("    {\"oversampling\": %.2f, \"grid\": [%d, %d], \"first_seconds\": %.4f, \"median_seconds\": %.4f,"
                " \"speedup\": %.1f, \"max_rel_error\": %.3e, \"q_at_max_error\": %.3f}%s\n",
                oversamplings[k], approx.gridX, approx.gridY, first, median, directSeconds / median, worst,
                worstQ, k + 1 < oversamplings.size() ? "," : "");
  }
  std::printf("  ],\n  \"peak_q\": %.4f, \"peak_S\": %.4f\n}\n", exact.peakQ, exact.peakS);
  return 0;
}
