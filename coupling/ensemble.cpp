#include "coupling/ensemble.hpp"

#include <algorithm>
#include <cmath>

#include "coupling/summary.hpp"

namespace rheoband::coupling {

EnsembleStat ensembleOf(const std::vector<particle::MeanSem>& perSeed) {
  EnsembleStat s;
  std::vector<double> means;
  for (const auto& v : perSeed) {
    if (std::isfinite(v.mean)) means.push_back(v.mean);
  }
  s.seeds = means.size();
  const particle::MeanSem c = combineSeedValues(perSeed);
  s.mean = c.mean;
  s.sem = c.sem;
  if (means.size() < 2) {
    s.sd = NAN;
    return s;
  }
  double ss = 0.0;
  for (double x : means) ss += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(ss / static_cast<double>(means.size() - 1));
  return s;
}

Decision decide(const particle::MeanSem& predicted, const EnsembleStat& measured, double resolution) {
  Decision d;
  if (std::isfinite(predicted.mean) && std::isfinite(measured.mean)) {
    const double ep = std::isfinite(predicted.sem) ? predicted.sem : 0.0;
    const double em = std::isfinite(measured.sem) ? measured.sem : 0.0;
    d.within2se = std::abs(predicted.mean - measured.mean) < 2.0 * std::sqrt(ep * ep + em * em);
  }
  if (std::isfinite(measured.sd)) {
    const double k = std::ceil(std::pow(2.0 * measured.sd / resolution, 2));
    d.seedsToResolve = std::max(2LL, static_cast<long long>(k));
  }
  return d;
}

}  // namespace rheoband::coupling
