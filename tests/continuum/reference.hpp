#pragma once
// Independent reference computations for the continuum tests: they share no code with the
// solvers (bisection and composite Simpson, elliptic functions from <cmath>).
#include <cmath>
#include <functional>
#include <numbers>

namespace rheoband::continuum::testing {

// Bisection to the last bit for f with a sign change on [a, b].
inline double bisection(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 200; ++i) {
    const double c = 0.5 * (a + b);
    if (c == a || c == b) break;
    const double fc = f(c);
    if ((fc > 0.0) == (fa > 0.0)) {
      a = c;
      fa = fc;
    } else {
      b = c;
    }
  }
  return 0.5 * (a + b);
}

inline double simpson(const std::function<double(double)>& f, double a, double b, int panels) {
  const double h = (b - a) / (2 * panels);
  double s = f(a) + f(b);
  for (int i = 1; i < 2 * panels; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return s * h / 3.0;
}

// Equal-area stress of sigma with weight: the low root on [gA, gMax], the high root on
// [gMin, gB], Simpson with 20000 panels, bisection on the stress in (sLo, sHi).
inline double equalAreaStress(const std::function<double(double)>& sigma,
                              const std::function<double(double)>& weight, double gA,
                              double gMax, double gMin, double gB, double sLo, double sHi) {
  auto area = [&](double s) {
    const double gl = bisection([&](double g) { return sigma(g) - s; }, gA, gMax);
    const double gh = bisection([&](double g) { return sigma(g) - s; }, gMin, gB);
    return simpson([&](double g) { return (sigma(g) - s) * weight(g); }, gl, gh, 20000);
  };
  return bisection(area, sLo, sHi);
}

// Jacobi sn(u | m) for |u| <= K(m): sin(phi) with F(phi | m) = u, phi by bisection.
inline double jacobiSn(double u, double m) {
  const double k = std::sqrt(m);
  const double phi = bisection([&](double p) { return std::ellint_1(k, p) - u; }, -std::numbers::pi / 2,
                               std::numbers::pi / 2);
  return std::sin(phi);
}

}  // namespace rheoband::continuum::testing
