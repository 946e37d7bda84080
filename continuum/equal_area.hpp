#pragma once
// The local stress-selection construction: the two plateau rates g_low < g_high with
// sigma_loc(g_low) = sigma_loc(g_high) = Sigma and a vanishing weighted area
// integral_{g_low}^{g_high} [sigma_loc - Sigma] weight(g) dg (docs/continuum.md, "Derivations").
// It seeds the Newton solve and decides quickly whether a curve can band at all; the solvers
// never impose it.
#include <functional>
#include <optional>
#include <vector>

#include "continuum/flow_curve.hpp"
#include "continuum/gradient.hpp"

namespace rheoband::continuum {

struct Binodal {
  double stress = 0.0;       // selected stress of the construction
  double rateLow = 0.0;      // g_low
  double rateHigh = 0.0;     // g_high
  double spinodalLow = 0.0;  // local maximum of sigma_loc
  double spinodalHigh = 0.0; // local minimum of sigma_loc
};

// A connected run of sampled rates where the slope is negative (a NaN slope counts as stable).
// An end at the first or the last sample is `open`: the run may go on beyond the samples. Any
// other end is a root of the slope, bisected to the last bit between its two bracketing samples.
struct DecreasingInterval {
  double low = 0.0;
  double high = 0.0;
  bool lowOpen = false;
  bool highOpen = false;
};

// Every decreasing run of the slope over `rates` (increasing), in order. The one unstable-window
// search of the project: the spinodals of equalAreaPair and the fit's unstable window.
std::vector<DecreasingInterval> decreasingIntervals(const std::function<double(double)>& slope,
                                                    const std::vector<double>& rates);

// Empty when the curve has no decreasing part in the scanned range (monotonic: no banding) or
// when no equal-area pair exists inside the curve's valid range. `rateHint` widens the scan.
std::optional<Binodal> equalAreaPair(const FlowCurve& curve, const Gradient& gradient,
                                     double rateHint = 0.0);

// Weighted area integral_{a}^{b} [sigma_loc(g) - stress] weight(g) dg (Gauss-Legendre panels).
double weightedArea(const FlowCurve& curve, const Gradient& gradient, double stress, double a,
                    double b);

}  // namespace rheoband::continuum
