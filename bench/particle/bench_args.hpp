#pragma once
// Shared by the particle benchmarks: the command-line pieces and the state point.
#include <cstdlib>
#include <string>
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
