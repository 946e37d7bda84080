#pragma once
// The output loop shared by the transient integrators (IDA relaxation, CVODE momentum form,
// spectral momentum form): step to each output time, record, stop at a solver failure (with a
// message) or once the stress residual is below TransientOptions::steadyTolerance.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "continuum/equal_area.hpp"
#include "continuum/transient.hpp"

namespace rheoband::continuum {

// The options' output times, or 64 log-spaced times from endTime * 1e-4 to endTime.
inline std::vector<double> transientOutputTimes(const TransientOptions& o) {
  if (!o.outputTimes.empty()) return o.outputTimes;
  std::vector<double> t;
  const double t0 = o.endTime * 1e-4;
  for (int k = 0; k < 64; ++k) t.push_back(t0 * std::pow(o.endTime / t0, k / 63.0));
  return t;
}

// The stress scale of the residual: the stress at the middle rate of g, or the depth of the
// unstable window when the curve has one.
inline double transientStressScale(const SteadyProblem& p, const std::vector<double>& g) {
  const auto [mn, mx] = std::minmax_element(g.begin(), g.end());
  double scale = std::abs(p.curve->stress(0.5 * (*mn + *mx)));
  if (auto band = equalAreaPair(*p.curve, p.gradient, p.rate)) {
    scale = std::max(scale, p.curve->stress(band->spinodalLow) - p.curve->stress(band->spinodalHigh));
  }
  return std::max(scale, 1e-300);
}

// The rate scale of the absolute tolerance: the largest |g| of the start, at least 1e-300.
inline double transientRateScale(const std::vector<double>& g0) {
  const auto [mn, mx] = std::minmax_element(g0.begin(), g0.end());
  return std::max({std::abs(*mn), std::abs(*mx), 1e-300});
}

// solveTo(tout, t) advances the solver to tout, sets the time reached and returns the solver's
// flag (negative: failure); record(t) appends one output to r (its residual last).
template <class SolveTo, class Record>
void advanceThroughOutputs(const TransientOptions& o, const char* solver, SolveTo solveTo,
                           Record record, TransientResult& r) {
  record(0.0);
  for (double tout : transientOutputTimes(o)) {
    if (tout <= 0.0 || tout > o.endTime) continue;
    double t = 0.0;
    const int flag = solveTo(tout, t);
    if (flag < 0) {
      r.message = std::string(solver) + " failed with flag " + std::to_string(flag) + " at t = " +
                  std::to_string(t);
      break;
    }
    record(t);
    if (o.steadyTolerance > 0.0 && r.residual.back() < o.steadyTolerance) {
      r.reachedSteady = true;
      break;
    }
  }
}

}  // namespace rheoband::continuum
