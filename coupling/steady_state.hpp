#pragma once
// Steady state judged from the data. The start of the stationary part of a series is found
// with MSER-5 (White 1997: truncate where the marginal standard error of the remaining batch
// means is smallest); the remaining window is then tested for a drift by comparing the means of
// its two halves with their block errors.
#include <cstddef>
#include <vector>

namespace rheoband::coupling {

struct SteadyState {
  std::size_t start;    // first sample of the stationary window
  double driftSigma;    // |mean(first half) - mean(second half)| / combined standard error
  bool stationary;      // driftSigma < 3
};

SteadyState detectSteadyState(const std::vector<double>& series, std::size_t earliest);

}  // namespace rheoband::coupling
