#include "continuum/equal_area.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace rheoband::continuum {

KappaForm kappaFormFromName(const std::string& name) {
  if (name == "constant") return KappaForm::kConstant;
  if (name == "dhont") return KappaForm::kDhont;
  if (name == "divergence") return KappaForm::kDivergence;
  throw std::invalid_argument("kappa form \"" + name +
                              "\" is not one of: constant, dhont, divergence");
}

std::string kappaFormName(KappaForm form) {
  switch (form) {
    case KappaForm::kDhont: return "dhont";
    case KappaForm::kDivergence: return "divergence";
    case KappaForm::kConstant: break;
  }
  return "constant";
}

namespace {

// Root of f on [a, b] with f(a), f(b) of opposite signs: bisection to the last bit (robust;
// the cost is irrelevant next to a solve).
template <class F>
double bisect(F&& f, double a, double b) {
  double fa = f(a);
  for (int it = 0; it < 200; ++it) {
    const double m = 0.5 * (a + b);
    if (m <= std::min(a, b) || m >= std::max(a, b)) break;
    const double fm = f(m);
    if (fm == 0.0) return m;
    if ((fm < 0.0) == (fa < 0.0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

// Root of f on [a, b] (sign change) by Newton steps with derivative df, falling back to
// bisection whenever a step leaves the bracket or does not shrink it fast enough.
template <class F, class D>
double safeNewton(F&& f, D&& df, double a, double b) {
  double fa = f(a);
  double x = 0.5 * (a + b);
  for (int it = 0; it < 100; ++it) {
    const double fx = f(x);
    if (fx == 0.0) return x;
    if ((fx < 0.0) == (fa < 0.0)) {
      a = x;
      fa = fx;
    } else {
      b = x;
    }
    const double width = std::abs(b - a);
    if (width <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(a), std::abs(b))) {
      break;
    }
    const double d = df(x);
    double next = d != 0.0 ? x - fx / d : 0.5 * (a + b);
    const double lo = std::min(a, b), hi = std::max(a, b);
    if (!(next > lo && next < hi)) next = 0.5 * (a + b);
    if (std::abs(next - x) < 1e-3 * std::numeric_limits<double>::epsilon() * std::abs(x)) return next;
    x = next;
  }
  return x;
}

}  // namespace

std::vector<DecreasingInterval> decreasingIntervals(const std::function<double(double)>& slope,
                                                    const std::vector<double>& rates) {
  std::vector<bool> negative(rates.size());
  for (std::size_t i = 0; i < rates.size(); ++i) negative[i] = slope(rates[i]) < 0.0;
  std::vector<DecreasingInterval> runs;
  std::size_t i = 0;
  while (i < rates.size()) {
    if (!negative[i]) {
      ++i;
      continue;
    }
    std::size_t k = i;
    while (k + 1 < rates.size() && negative[k + 1]) ++k;
    DecreasingInterval run;
    run.lowOpen = i == 0;
    run.highOpen = k + 1 == rates.size();
    run.low = run.lowOpen ? rates[i] : bisect(slope, rates[i - 1], rates[i]);
    run.high = run.highOpen ? rates[k] : bisect(slope, rates[k], rates[k + 1]);
    runs.push_back(run);
    i = k + 1;
  }
  return runs;
}

double weightedArea(const FlowCurve& curve, const Gradient& gradient, double stress, double a,
                    double b) {
  // 8-point Gauss-Legendre on 64 panels: the integrand is smooth, the sum is exact to ~1e-14.
  static constexpr std::array<double, 4> kX = {0.1834346424956498, 0.5255324099163290,
                                               0.7966664774136267, 0.9602898564975363};
  static constexpr std::array<double, 4> kW = {0.3626837833783620, 0.3137066458778873,
                                               0.2223810344533745, 0.1012285362903763};
  constexpr int kPanels = 24;
  const double h = (b - a) / kPanels;
  double sum = 0.0;
  for (int p = 0; p < kPanels; ++p) {
    const double c = a + (p + 0.5) * h;
    for (std::size_t k = 0; k < kX.size(); ++k) {
      for (double sgn : {-1.0, 1.0}) {
        const double g = c + sgn * 0.5 * h * kX[k];
        sum += kW[k] * (curve.stress(g) - stress) * gradient.areaWeight(g);
      }
    }
  }
  return sum * 0.5 * h;
}

std::optional<Binodal> equalAreaPair(const FlowCurve& curve, const Gradient& gradient,
                                     double rateHint) {
  const auto [lo, hi] = curve.validRange();
  const double scale = std::max(curve.rateScale(), std::abs(rateHint));
  // A fitted curve is trusted on its data range, but its equal-area roots may lie somewhat
  // outside it (the caller warns): scan a decade beyond each end.
  const double scanLo = std::isfinite(lo) ? (lo > 0.0 ? 0.1 * lo : lo) : -10.0 * scale;
  const double scanHi = std::isfinite(hi) ? 10.0 * hi : 100.0 * scale;
  const double rootHi = std::isfinite(hi) ? 10.0 * hi : hi;
  // Linear and logarithmic samples, so that structure at very small rates (a regularized yield
  // stress) is seen as well as structure at the curve's own scale.
  std::vector<double> lin, logs;
  constexpr int kSamples = 600;
  for (int i = 0; i <= kSamples; ++i) lin.push_back(scanLo + (scanHi - scanLo) * i / kSamples);
  if (scanHi > 0.0) {
    const double logLo = std::log(std::max(scanLo, 0.0) > 0.0 ? scanLo : 1e-9 * scale);
    const double logHi = std::log(scanHi);
    for (int i = 0; i <= kSamples; ++i) logs.push_back(std::exp(logLo + (logHi - logLo) * i / kSamples));
  }
  std::vector<double> gs(lin.size() + logs.size());
  std::merge(lin.begin(), lin.end(), logs.begin(), logs.end(), gs.begin());
  gs.erase(std::unique(gs.begin(), gs.end()), gs.end());

  // The first local maximum and the local minimum after it: the first decreasing run that
  // starts inside the scan; none when that run reaches the end of the scan.
  const auto runs = decreasingIntervals([&](double g) { return curve.slope(g); }, gs);
  const auto first = std::find_if(runs.begin(), runs.end(),
                                  [](const DecreasingInterval& r) { return !r.lowOpen; });
  if (first == runs.end() || first->highOpen) return std::nullopt;
  const double gMax = first->low;
  const double gMin = first->high;

  const double sTop = curve.stress(gMax);
  const double sBottom = std::max(curve.stress(gMin), curve.stress(scanLo));
  auto stressMinus = [&](double s) { return [&curve, s](double g) { return curve.stress(g) - s; }; };
  auto slopeOf = [&](double g) { return curve.slope(g); };
  auto lowRoot = [&](double s) { return safeNewton(stressMinus(s), slopeOf, scanLo, gMax); };
  auto highRoot = [&](double s) -> double {
    double b = std::max(2.0 * gMin, gMin + scale);
    while (curve.stress(b) < s) {
      if (b >= rootHi) return std::numeric_limits<double>::quiet_NaN();
      b = std::min(rootHi, 2.0 * b);
    }
    return safeNewton(stressMinus(s), slopeOf, gMin, b);
  };
  auto area = [&](double s) {
    const double gh = highRoot(s);
    if (std::isnan(gh)) return -std::numeric_limits<double>::infinity();
    return weightedArea(curve, gradient, s, lowRoot(s), gh);
  };
  // The area falls monotonically with the stress; a pair exists iff it changes sign.
  const double aBottom = area(sBottom);
  const double aTop = area(sTop);
  if (!(aBottom > 0.0 && aTop < 0.0)) return std::nullopt;
  // d area / d stress = -integral of the weight (the integrand vanishes at both roots).
  auto areaSlope = [&](double s) {
    const double gh = highRoot(s);
    if (std::isnan(gh)) return 0.0;
    const double gl = lowRoot(s);
    double w = 0.0;
    constexpr int kPoints = 32;
    for (int i = 0; i < kPoints; ++i) w += gradient.areaWeight(gl + (i + 0.5) * (gh - gl) / kPoints);
    return -w * (gh - gl) / kPoints;
  };
  const double s = safeNewton(area, areaSlope, sBottom, sTop);
  Binodal b;
  b.stress = s;
  b.rateLow = lowRoot(s);
  b.rateHigh = highRoot(s);
  b.spinodalLow = gMax;
  b.spinodalHigh = gMin;
  return b;
}

}  // namespace rheoband::continuum
