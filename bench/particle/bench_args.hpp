#pragma once
// Shared by the particle benchmarks: the command-line pieces and the state point.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "particle/system_params.hpp"

// "1,2" -> {1, 2}
inline std::vector<int> parseThreadList(const char* text) {
  std::vector<int> threads;
  for (const char* p = text; *p != '\0';) {
    threads.push_back(std::atoi(p));
    while (*p != '\0' && *p != ',') ++p;
    if (*p == ',') ++p;
  }
  return threads;
}

// A particle count: a plain number of at least 2.
inline bool parseParticleCount(const std::string& arg, long long& n) {
  if (arg.empty() || arg.find_first_not_of("0123456789") != std::string::npos) return false;
  n = std::atoll(arg.c_str());
  return n >= 2;
}

// The benchmarks' state point (phi = 0.75, u = 2e-4, b = 2; seed 1, relaxed for 300 steps).
inline rheoband::particle::SystemParams benchStatePoint(long long n) {
  rheoband::particle::SystemParams p;
  p.n = n;
  p.phi = 0.75;
  p.u = 2e-4;
  p.damping = 2.0;
  p.seed = 1;
  p.relaxSteps = 300;
  return p;
}

// The benchmarks' command line: particle counts, "--threads 1,2", and each program's own
// integer and real options ("--name value"). On an unknown argument it prints one line, the
// argument and the usage, and returns false.
struct BenchArgs {
  std::vector<long long> sizes;
  std::vector<int> threads = {1, 2};
};
inline bool parseBenchArgs(int argc, char** argv, const char* program, const char* usage,
                           const std::vector<std::pair<std::string, long long*>>& integers,
                           const std::vector<std::pair<std::string, double*>>& reals,
                           BenchArgs& out) {
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    long long* integer = nullptr;
    double* real = nullptr;
    for (const auto& [name, value] : integers) integer = arg == name ? value : integer;
    for (const auto& [name, value] : reals) real = arg == name ? value : real;
    const bool hasValue = a + 1 < argc;
    if (integer != nullptr && hasValue) {
      *integer = std::atoll(argv[++a]);
    } else if (real != nullptr && hasValue) {
      *real = std::atof(argv[++a]);
    } else if (arg == "--threads" && hasValue) {
      out.threads = parseThreadList(argv[++a]);
    } else if (long long n = 0; parseParticleCount(arg, n)) {
      out.sizes.push_back(n);
    } else {
      std::fprintf(stderr, "%s: unknown argument '%s'; usage: %s %s\n", program, arg.c_str(),
                   program, usage);
      return false;
    }
  }
  return true;
}
