#pragma once
// Statistics over the seeds of an ensemble (independent large runs of one rate), and whether a
// comparison with a prediction decides: the prediction and the ensemble mean differ by less than
// two combined standard errors, and how many seeds the per-seed scatter needs to resolve a given
// difference.
#include <cstddef>
#include <optional>
#include <vector>

#include "particle/block_average.hpp"

namespace rheoband::coupling {

struct EnsembleStat {
  std::size_t seeds = 0;  // values that entered (finite means)
  double mean = 0.0;      // the seeds' mean (NaN without seeds)
  double sem = 0.0;       // combineSeeds: the larger of sd / sqrt(seeds) and the combined run errors
  double sd = 0.0;        // per-seed standard deviation, n - 1 (NaN below two seeds)
};

// Over per-seed values {mean, sem}; entries with a non-finite mean are left out.
EnsembleStat ensembleOf(const std::vector<particle::MeanSem>& perSeed);

struct Decision {
  // |predicted - measured| < 2 sqrt(sem_p^2 + sem_m^2) (a missing sem counts as 0); none when
  // either mean is missing.
  std::optional<bool> within2se;
  // The seeds K whose standard error sd / sqrt(K) brings two standard errors down to
  // `resolution`: K = ceil((2 sd / resolution)^2), at least 2 (the least that has a scatter);
  // none below two seeds (no scatter to scale).
  std::optional<long long> seedsToResolve;
};

Decision decide(const particle::MeanSem& predicted, const EnsembleStat& measured, double resolution);

}  // namespace rheoband::coupling
