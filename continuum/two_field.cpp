// The constant-pressure curve, the semi-analytic selection (kappa_phi = 0) and its bootstrap.
#include "continuum/number_text.hpp"
#include "continuum/two_field.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "continuum/equal_area.hpp"
#include "continuum/gradient.hpp"

namespace rheoband::continuum {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double lowestAdmittedRate(const FlowSurface& s) {
  // With the regularization the stress vanishes at rest, so a slow band may sit at gdot ~ 0.
  return s.regularization() > 0.0 ? 0.0 : s.rateRange().first;
}

double surfaceRateScale(const FlowSurface& s) {
  const auto [lo, hi] = s.rateRange();
  return lo > 0.0 ? std::sqrt(lo * hi) : 0.5 * hi;
}

enum class PhiRoot { kFound, kNoBracket, kNonMonotonic };

// Root of P(g, phi) = level in phi. Inside the phi axis: safeguarded Newton on the bracket of
// the axis ends; outside it the surface is linear in phi (the splines' continuation), so the root
// there is explicit. Requires dP/dphi > 0 at the root.
PhiRoot phiRoot(const FlowSurface& s, double g, double level, double& phi) {
  const auto [p0, p1] = s.phiRange();
  const double span = p1 - p0;
  phi = kNaN;
  const SurfaceValue bottom = s.pressure(g, p0), top = s.pressure(g, p1);
  if (level <= bottom.value) {
    if (!(bottom.dPhi > 0.0)) return PhiRoot::kNonMonotonic;
    phi = p0 + (level - bottom.value) / bottom.dPhi;
    return PhiRoot::kFound;
  }
  if (level >= top.value) {
    if (!(top.dPhi > 0.0)) return PhiRoot::kNonMonotonic;
    phi = p1 + (level - top.value) / top.dPhi;
    return PhiRoot::kFound;
  }
  double lo = p0, hi = p1;
  double x = lo + (level - bottom.value) * span / (top.value - bottom.value);
  double slope = 0.0;
  const double tol = 4.0 * std::numeric_limits<double>::epsilon() * (std::abs(x) + span);
  for (int it = 0; it < 60; ++it) {
    const SurfaceValue p = s.pressure(g, x);
    const double f = p.value - level;
    slope = p.dPhi;
    if (f == 0.0) break;
    if (f < 0.0) lo = x; else hi = x;
    double next = slope > 0.0 ? x - f / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool done = std::abs(next - x) <= tol;
    x = next;
    if (done || hi - lo <= tol) break;
  }
  if (!(slope > 0.0)) return PhiRoot::kNonMonotonic;
  phi = x;
  return PhiRoot::kFound;
}

BandState bandState(const FlowSurface& s, double g, double phi) {
  BandState b;
  b.rate = g;
  b.phi = phi;
  s.evaluate(g, phi, b.stress, b.pressure);
  return b;
}

struct Candidate {
  bool valid = false;
  bool nonMonotonic = false;  // a band state needs dP/dphi <= 0
  double pressure = 0.0, excess = 0.0;  // excess: lever-rule mean density - phi_bar
  double stress = 0.0, rateLow = 0.0, rateHigh = 0.0, phiLow = 0.0, phiHigh = 0.0, fraction = 0.0;
};

Candidate candidate(const std::shared_ptr<const FlowSurface>& s, double rate, double phiMean,
                    double pressure) {
  Candidate c;
  c.pressure = pressure;
  const ConstantPressureCurve curve(s, pressure);
  const auto pair = equalAreaPair(curve, Gradient{}, rate);
  if (!pair || !(rate > pair->rateLow && rate < pair->rateHigh)) return c;
  const PhiRoot rl = phiRoot(*s, pair->rateLow, pressure, c.phiLow);
  const PhiRoot rh = phiRoot(*s, pair->rateHigh, pressure, c.phiHigh);
  if (rl != PhiRoot::kFound || rh != PhiRoot::kFound) {
    c.nonMonotonic = rl == PhiRoot::kNonMonotonic || rh == PhiRoot::kNonMonotonic;
    return c;
  }
  c.valid = std::isfinite(pair->stress);
  c.stress = pair->stress;
  c.rateLow = pair->rateLow;
  c.rateHigh = pair->rateHigh;
  c.fraction = (rate - c.rateLow) / (c.rateHigh - c.rateLow);
  c.excess = c.fraction * c.phiHigh + (1.0 - c.fraction) * c.phiLow - phiMean;
  return c;
}

// Illinois regula falsi on the density excess between two valid candidates of opposite sign.
Candidate refine(const std::shared_ptr<const FlowSurface>& s, double rate, double phiMean,
                 Candidate a, Candidate b, double scale) {
  int side = 0;
  double fa = a.excess, fb = b.excess;
  for (int it = 0; it < 100; ++it) {
    double x = (a.pressure * fb - b.pressure * fa) / (fb - fa);
    if (!(x > std::min(a.pressure, b.pressure) && x < std::max(a.pressure, b.pressure))) {
      x = 0.5 * (a.pressure + b.pressure);
    }
    Candidate c = candidate(s, rate, phiMean, x);
    if (!c.valid) {
      // The branch ends inside the bracket: keep the half next to a.
      c = candidate(s, rate, phiMean, 0.5 * (a.pressure + x));
      if (!c.valid) return std::abs(fa) < std::abs(fb) ? a : b;
    }
    // The lever-rule density is known to round-off at best.
    if (std::abs(c.excess) <= 4.0 * std::numeric_limits<double>::epsilon() * (std::abs(phiMean) + 1.0)) {
      return c;
    }
    if ((c.excess > 0.0) == (fb > 0.0)) {
      b = c;
      fb = c.excess;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c;
      fa = c.excess;
      if (side == 1) fb *= 0.5;
      side = 1;
    }
    if (std::abs(b.pressure - a.pressure) <= 4.0 * std::numeric_limits<double>::epsilon() * scale) break;
  }
  return std::abs(a.excess) < std::abs(b.excess) ? a : b;
}

}  // namespace

ConstantVolumeCurve::ConstantVolumeCurve(std::shared_ptr<const FlowSurface> surface, double phi)
    : surface_(std::move(surface)), phi_(phi) {}

std::map<std::string, double> ConstantVolumeCurve::parameters() const {
  return {{"phi", phi_}, {"regularization", surface_->regularization()}};
}

std::pair<double, double> ConstantVolumeCurve::validRange() const {
  return {lowestAdmittedRate(*surface_), surface_->rateRange().second};
}

double ConstantVolumeCurve::rateScale() const { return surfaceRateScale(*surface_); }

ConstantPressureCurve::ConstantPressureCurve(std::shared_ptr<const FlowSurface> surface,
                                             double pressure)
    : surface_(std::move(surface)), pressure_(pressure) {}

double ConstantPressureCurve::phiAt(double g) const {
  double phi = kNaN;
  phiRoot(*surface_, g, pressure_, phi);
  return phi;
}

double ConstantPressureCurve::stress(double g) const {
  const double phi = phiAt(g);
  return std::isnan(phi) ? kNaN : surface_->stress(g, phi).value;
}

double ConstantPressureCurve::slope(double g) const {
  const double phi = phiAt(g);
  if (std::isnan(phi)) return kNaN;
  SurfaceValue s, p;
  surface_->evaluate(g, phi, s, p);
  return s.dRate - s.dPhi * p.dRate / p.dPhi;
}

std::pair<double, double> ConstantPressureCurve::validRange() const {
  return {lowestAdmittedRate(*surface_), surface_->rateRange().second};
}

double ConstantPressureCurve::rateScale() const { return surfaceRateScale(*surface_); }

TwoFieldSelection selectConstantPressure(std::shared_ptr<const FlowSurface> surface, double rate,
                                         double phiMean, double pressureHint) {
  if (!surface) throw std::invalid_argument("selectConstantPressure: no surface");
  TwoFieldSelection sel;
  sel.rate = rate;
  sel.phiMean = phiMean;
  const BandState flat = bandState(*surface, rate, phiMean);
  sel.stress = flat.stress.value;
  sel.pressure = flat.pressure.value;
  sel.rateLow = sel.rateHigh = rate;
  sel.phiLow = sel.phiHigh = phiMean;
  sel.slow = sel.fast = flat;

  // The pressure range to scan: the grid's, widened by half its extent on each side.
  double pMin = std::numeric_limits<double>::infinity(), pMax = -pMin;
  for (const auto& row : surface->grid().pressure) {
    for (double v : row) {
      pMin = std::min(pMin, v);
      pMax = std::max(pMax, v);
    }
  }
  const double extent = std::max(pMax - pMin, 1e-300);
  bool nonMonotonic = false;
  auto scan = [&](double lo, double hi, int points) -> std::optional<Candidate> {
    std::optional<Candidate> previous;
    for (int k = 0; k <= points; ++k) {
      const Candidate c = candidate(surface, rate, phiMean, lo + (hi - lo) * k / points);
      nonMonotonic = nonMonotonic || c.nonMonotonic;
      if (!c.valid) {
        previous.reset();
        continue;
      }
      if (c.excess == 0.0) return c;
      if (previous && (previous->excess > 0.0) != (c.excess > 0.0)) {
        return refine(surface, rate, phiMean, *previous, c, extent);
      }
      previous = c;
    }
    return std::nullopt;
  };
  // Outwards from the hint (or from the homogeneous pressure) in doubling steps, then the whole
  // range: the root is usually near the homogeneous pressure, and each candidate costs an
  // equal-area construction.
  std::optional<Candidate> root;
  const double centre = std::isfinite(pressureHint) ? pressureHint : flat.pressure.value;
  {
    const Candidate c0 = candidate(surface, rate, phiMean, centre);
    nonMonotonic = c0.nonMonotonic;
    const double densityTol = 4.0 * std::numeric_limits<double>::epsilon() * (std::abs(phiMean) + 1.0);
    if (c0.valid && std::abs(c0.excess) <= densityTol) root = c0;
    if (c0.valid && !root) {
      double step = 0.01 * extent;
      Candidate last = c0;
      // Walk in the direction that reduces the density excess.
      const double dir = c0.excess > 0.0 ? -1.0 : 1.0;
      for (int k = 0; k < 12 && !root; ++k, step *= 2.0) {
        const Candidate c = candidate(surface, rate, phiMean, last.pressure + dir * step);
        nonMonotonic = nonMonotonic || c.nonMonotonic;
        if (!c.valid) break;
        if (c.excess == 0.0 || (c.excess > 0.0) != (last.excess > 0.0)) {
          root = c.excess == 0.0 ? c : refine(surface, rate, phiMean, last, c, extent);
        }
        last = c;
      }
    }
  }
  if (!root) root = scan(pMin - 0.5 * extent, pMax + 0.5 * extent, 32);

  if (root) {
    sel.banded = true;
    sel.stress = root->stress;
    sel.pressure = root->pressure;
    sel.rateLow = root->rateLow;
    sel.rateHigh = root->rateHigh;
    sel.phiLow = root->phiLow;
    sel.phiHigh = root->phiHigh;
    sel.fractionHigh = root->fraction;
    sel.slow = bandState(*surface, root->rateLow, root->phiLow);
    sel.fast = bandState(*surface, root->rateHigh, root->phiHigh);
    sel.message = "banded: equal areas on the constant-pressure curve, rate and density lever rules";
    const auto [phi0, phi1] = surface->phiRange();
    const auto [rate0, rate1] = surface->rateRange();
    for (const BandState* b : {&sel.slow, &sel.fast}) {
      const std::string which = b == &sel.slow ? "slow" : "fast";
      if (b->phi < phi0 || b->phi > phi1) {
        sel.warnings.push_back("the " + which + " band's density " + numberText(b->phi) +
                               " lies outside the surface's phi range [" + numberText(phi0) + ", " +
                               numberText(phi1) + "]: the prediction extrapolates the surface");
      }
      if (b->rate < rate0 || b->rate > rate1) {
        sel.warnings.push_back("the " + which + " band's rate " + numberText(b->rate) +
                               " lies outside the surface's rate range [" + numberText(rate0) + ", " +
                               numberText(rate1) + "]: the prediction extrapolates the surface");
      }
    }
    return sel;
  }
  // Homogeneous: the fraction is that of the side of the constant-volume pair the rate lies on.
  const auto pair = equalAreaPair(ConstantVolumeCurve(surface, phiMean), Gradient{}, rate);
  sel.fractionHigh = pair && rate >= pair->rateHigh ? 1.0 : 0.0;
  if (!(flat.pressure.dPhi > 0.0)) {
    sel.admissible = false;
    sel.inadmissible = "the homogeneous flow has dP/dphi = " + numberText(flat.pressure.dPhi) +
                       " <= 0 at rate " + numberText(rate) + ", phi " + numberText(phiMean) +
                       " (cavitation or cracking) and no banded state with dP/dphi > 0 exists";
    sel.message = "no admissible state: " + sel.inadmissible;
  } else if (nonMonotonic) {
    sel.admissible = false;
    sel.inadmissible = "the constant-pressure bands would need dP/dphi <= 0 (cavitation or "
                       "cracking)";
    sel.message = "no admissible banded state: " + sel.inadmissible;
  } else {
    sel.message = "no banding: no pressure gives an equal-area pair of the constant-pressure "
                  "curve around the rate that satisfies the density lever rule; the flow is "
                  "homogeneous";
  }
  return sel;
}

namespace {

struct Accumulator {
  long n = 0;
  double mean = 0.0, m2 = 0.0;
  void add(double x) {
    ++n;
    const double d = x - mean;
    mean += d / n;
    m2 += d * (x - mean);
  }
  Spread spread() const { return {mean, n > 1 ? std::sqrt(m2 / (n - 1)) : 0.0}; }
};

// Fluid fraction and stress of the one-field (constant-volume) equal-area construction.
std::pair<double, double> oneFieldAnswer(const std::shared_ptr<const FlowSurface>& s, double rate,
                                         double phiMean) {
  const auto pair = equalAreaPair(ConstantVolumeCurve(s, phiMean), Gradient{}, rate);
  if (pair && rate > pair->rateLow && rate < pair->rateHigh) {
    return {pair->stress, (rate - pair->rateLow) / (pair->rateHigh - pair->rateLow)};
  }
  return {s->stress(rate, phiMean).value, pair && rate >= pair->rateHigh ? 1.0 : 0.0};
}

}  // namespace

SelectionBootstrap bootstrapSelection(const SurfaceGrid& grid, double rate, double phiMean,
                                      int samples, std::uint64_t seed, double pressureHint) {
  SelectionBootstrap b;
  b.samples = std::max(samples, 0);
  Accumulator stress, pressure, phiLow, phiHigh, fraction, contrast, stressShift, fractionShift;
  Accumulator slowPp, slowPg, slowSp, fastPp, fastPg, fastSp;
  for (int k = 0; k < b.samples; ++k) {
    auto s = std::make_shared<const FlowSurface>(resampleSurface(grid, seed + k));
    const TwoFieldSelection sel = selectConstantPressure(s, rate, phiMean, pressureHint);
    const auto [stress1, fraction1] = oneFieldAnswer(s, rate, phiMean);
    stressShift.add(sel.stress - stress1);
    fractionShift.add(sel.fractionHigh - fraction1);
    if (!sel.banded) continue;
    ++b.banded;
    stress.add(sel.stress);
    pressure.add(sel.pressure);
    phiLow.add(sel.phiLow);
    phiHigh.add(sel.phiHigh);
    fraction.add(sel.fractionHigh);
    contrast.add(sel.phiLow - sel.phiHigh);
    slowPp.add(sel.slow.pressure.dPhi);
    slowPg.add(sel.slow.pressure.dRate);
    slowSp.add(sel.slow.stress.dPhi);
    fastPp.add(sel.fast.pressure.dPhi);
    fastPg.add(sel.fast.pressure.dRate);
    fastSp.add(sel.fast.stress.dPhi);
  }
  b.stress = stress.spread();
  b.pressure = pressure.spread();
  b.phiLow = phiLow.spread();
  b.phiHigh = phiHigh.spread();
  b.fractionHigh = fraction.spread();
  b.densityContrast = contrast.spread();
  b.slow = {slowPp.spread(), slowPg.spread(), slowSp.spread()};
  b.fast = {fastPp.spread(), fastPg.spread(), fastSp.spread()};
  b.stressShift = stressShift.spread();
  b.fractionShift = fractionShift.spread();
  return b;
}

}  // namespace rheoband::continuum
