#pragma once
// Band analysis of a computed profile: plateau rates, interface position and width.
#include <vector>

namespace rheoband::continuum {

// A half period [0, H] with mirror walls, cell-centre rates g_k at (k + 1/2) h.
struct HalfProfile {
  double rateLow = 0.0, rateHigh = 0.0;  // the rates at the two walls (extrapolated to the wall)
  double amplitude = 0.0;                // rateHigh - rateLow
  bool fastLeft = true;                  // the fast band touches y = 0
  double interface = 0.0;                // where g = (rateLow + rateHigh)/2
  double width = 0.0;                    // (1/2) integral (1 - X^2) dy, X in [-1, 1]: tanh's w
  double slopeWidth = 0.0;               // amplitude / (2 max |g'|): also tanh's w
};
HalfProfile analyzeHalfPeriod(const std::vector<double>& g, double h);

}  // namespace rheoband::continuum
