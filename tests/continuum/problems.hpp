#pragma once
// Problems shared by the continuum tests.
#include <memory>

#include "continuum/flow_curve.hpp"
#include "continuum/steady.hpp"

namespace rheoband::continuum::testing {

// The cubic of docs/continuum.md: a = delta = 1, g_m = 2, Sigma* = 1, so the interface width is
// w = sqrt(2 kappa).
inline SteadyProblem cubicProblem(double kappa, double height, double rate) {
  SteadyProblem p;
  p.curve = std::make_shared<CubicCurve>(1.0, 1.0, 1.0, 2.0);
  p.gradient.kappa0 = kappa;
  p.height = height;
  p.rate = rate;
  return p;
}

}  // namespace rheoband::continuum::testing
