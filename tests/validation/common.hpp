#pragma once
// What both validation tests share: a scratch directory and an independent log-log slope.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "coupling/validate.hpp"

namespace rheoband::validation_test {

// Per process: test runs of other checkouts on the same machine use the same names.
inline std::string scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("rheoband_validation_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir.string();
}

// Slope of log(stress) against log(rate) by the normal equations (not coupling::logLogSlope).
inline double slopeOf(const coupling::Curve& c) {
  double mx = 0, my = 0;
  const auto n = static_cast<double>(c.points.size());
  for (const auto& p : c.points) {
    mx += std::log(p.rate) / n;
    my += std::log(p.stress.mean) / n;
  }
  double sxy = 0, sxx = 0;
  for (const auto& p : c.points) {
    sxy += (std::log(p.rate) - mx) * (std::log(p.stress.mean) - my);
    sxx += (std::log(p.rate) - mx) * (std::log(p.rate) - mx);
  }
  return sxy / sxx;
}

inline double combinedSem(const coupling::Value& a, const coupling::Value& b) {
  return std::sqrt(a.sem * a.sem + b.sem * b.sem);
}

}  // namespace rheoband::validation_test
