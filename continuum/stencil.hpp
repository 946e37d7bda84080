#pragma once
// Fourth-order cell stresses s_i = sigma_loc(g_i) - [gradient term]_i on a uniform grid, shared
// by every solver. g holds point values at cell centres with two ghost cells on each side (the
// caller fills them: reflection for the half-period problem, wrap-around when periodic).
#include <array>

#include "continuum/flow_curve.hpp"
#include "continuum/gradient.hpp"

namespace rheoband::continuum {

class StressStencil {
 public:
  static constexpr int kHalfWidth = 2;
  StressStencil(const FlowCurve& curve, const Gradient& gradient, double h)
      : curve_(curve), gradient_(gradient), h_(h) {}

  // gExt points at g_{i-2}: s_i from gExt[0..4] on the uniform grid.
  double stress(const double* gExt) const { return stress(gExt, 1.0, 0.0, 1.0); }
  std::array<double, 5> jacobian(const double* gExt) const { return jacobian(gExt, 1.0, 0.0, 1.0); }

  // On a mapped grid y = Y(xi), uniform in xi with spacing h: g_yy = a D2 g + b D1 g and
  // g_y = e D1 g with a = 1/Y'^2, b = -Y''/Y'^3, e = 1/Y' at the cell (D in xi).
  double stress(const double* gExt, double a, double b, double e) const {
    const double g = gExt[2];
    const double d1 = firstDerivative(gExt);
    const double gyy = a * secondDerivative(gExt) + b * d1;
    double s = curve_.stress(g) - gradient_.kappa(g) * gyy;
    if (gradient_.form == KappaForm::kDivergence) {
      const double gy = e * d1;
      s -= gradient_.kappaPrime(g) * gy * gy;
    }
    return s;
  }
  // d s_i / d g_{i+o}, o = -2..2, into d[o+2].
  std::array<double, 5> jacobian(const double* gExt, double a, double b, double e) const {
    const double g = gExt[2];
    const double kap = gradient_.kappa(g);
    const double kp = gradient_.kappaPrime(g);
    const double d1 = firstDerivative(gExt);
    std::array<double, 5> d{};
    for (int o = 0; o < 5; ++o) d[o] = -kap * (a * kD2[o] / (h_ * h_) + b * kD1[o] / h_);
    d[2] += curve_.slope(g) - kp * (a * secondDerivative(gExt) + b * d1);
    if (gradient_.form == KappaForm::kDivergence) {
      const double gy = e * d1;
      for (int o = 0; o < 5; ++o) d[o] -= 2.0 * kp * gy * e * kD1[o] / h_;
    }
    return d;
  }
  // Grouped so that a constant profile gives exactly zero (an exactly homogeneous start must
  // stay exactly homogeneous: it is a steady state, unstable inside the spinodal).
  double secondDerivative(const double* gExt) const {
    return (16.0 * (gExt[1] + gExt[3]) - (gExt[0] + gExt[4]) - 30.0 * gExt[2]) / (12.0 * h_ * h_);
  }
  double firstDerivative(const double* gExt) const {
    return (8.0 * (gExt[3] - gExt[1]) - (gExt[4] - gExt[0])) / (12.0 * h_);
  }
  double h() const { return h_; }

 private:
  static constexpr std::array<double, 5> kD2 = {-1.0 / 12, 16.0 / 12, -30.0 / 12, 16.0 / 12,
                                                -1.0 / 12};
  static constexpr std::array<double, 5> kD1 = {1.0 / 12, -8.0 / 12, 0.0, 8.0 / 12, -1.0 / 12};
  const FlowCurve& curve_;
  const Gradient& gradient_;
  double h_;
};

}  // namespace rheoband::continuum
