#include "continuum/profile_analysis.hpp"

#include <algorithm>
#include <cmath>

namespace rheoband::continuum {

namespace {

// Value at the mirror wall of an even function sampled at h/2, 3h/2, 5h/2 (Lagrange in y^2;
// fourth order).
double wallValue(double g1, double g2, double g3) {
  return 1.171875 * g1 - 0.1953125 * g2 + 0.0234375 * g3;
}

}  // namespace

HalfProfile analyzeHalfPeriod(const std::vector<double>& g, double h) {
  HalfProfile a;
  const int m = static_cast<int>(g.size());
  if (m < 4) return a;
  const double left = wallValue(g[0], g[1], g[2]);
  const double right = wallValue(g[m - 1], g[m - 2], g[m - 3]);
  a.fastLeft = left >= right;
  a.rateHigh = std::max(left, right);
  a.rateLow = std::min(left, right);
  a.amplitude = a.rateHigh - a.rateLow;
  if (!(a.amplitude > 0.0)) return a;
  const double mid = 0.5 * (a.rateHigh + a.rateLow);
  // Mirror-extended accessor.
  auto at = [&](int k) { return g[k < 0 ? -k - 1 : (k >= m ? 2 * m - 1 - k : k)]; };
  // Crossing: cubic through four neighbours, root by bisection.
  for (int k = 0; k + 1 < m; ++k) {
    if ((g[k] - mid) * (g[k + 1] - mid) > 0.0) continue;
    const double v[4] = {at(k - 1), at(k), at(k + 1), at(k + 2)};
    auto p = [&](double t) {  // t = 0 at cell k, 1 at k+1
      const double tm1 = t + 1.0, t1 = t - 1.0, t2 = t - 2.0;
      return -v[0] * t * t1 * t2 / 6.0 + v[1] * tm1 * t1 * t2 / 2.0 - v[2] * tm1 * t * t2 / 2.0 +
             v[3] * tm1 * t * t1 / 6.0 - mid;
    };
    double lo = 0.0, hi = 1.0;
    const double plo = p(lo);
    for (int it = 0; it < 60; ++it) {
      const double c = 0.5 * (lo + hi);
      if ((p(c) > 0.0) == (plo > 0.0)) lo = c; else hi = c;
    }
    a.interface = (k + 0.5 + 0.5 * (lo + hi)) * h;
    break;
  }
  double integral = 0.0;
  for (double v : g) {
    const double x = (2.0 * v - a.rateHigh - a.rateLow) / a.amplitude;
    integral += h * (1.0 - x * x);
  }
  a.width = 0.5 * integral;
  // Slope at faces (fourth order), maximum refined by a parabola.
  std::vector<double> d(m + 1);
  for (int f = 0; f <= m; ++f) {
    d[f] = std::abs(at(f - 2) - 27.0 * at(f - 1) + 27.0 * at(f) - at(f + 1)) / (24.0 * h);
  }
  const auto it = std::max_element(d.begin(), d.end());
  const int f = static_cast<int>(it - d.begin());
  double dmax = *it;
  if (f > 0 && f < m) {
    const double c = d[f], l = d[f - 1], r = d[f + 1];
    const double denom = l - 2.0 * c + r;
    if (denom < 0.0) {
      const double t = 0.5 * (l - r) / denom;
      dmax = c - 0.25 * (l - r) * t;
    }
  }
  a.slopeWidth = a.amplitude / (2.0 * dmax);
  return a;
}

}  // namespace rheoband::continuum
