#include "coupling/steady_state.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "particle/block_average.hpp"

namespace rheoband::coupling {

SteadyState detectSteadyState(const std::vector<double>& series, std::size_t earliest) {
  constexpr std::size_t kBatch = 5;
  const std::size_t n = series.size();
  std::vector<double> batches;
  for (std::size_t b = 0; (b + 1) * kBatch <= n; ++b) {
    double sum = 0;
    for (std::size_t k = 0; k < kBatch; ++k) sum += series[b * kBatch + k];
    batches.push_back(sum / kBatch);
  }
  std::size_t bestStart = 0;
  double best = std::numeric_limits<double>::infinity();
  // truncation is searched over the first half only (the usual MSER rule)
  for (std::size_t d = 0; d + 1 < batches.size() && d <= batches.size() / 2; ++d) {
    const double m = static_cast<double>(batches.size() - d);
    double mean = 0;
    for (std::size_t k = d; k < batches.size(); ++k) mean += batches[k];
    mean /= m;
    double ss = 0;
    for (std::size_t k = d; k < batches.size(); ++k) ss += (batches[k] - mean) * (batches[k] - mean);
    const double mser = ss / (m * m);
    if (mser < best) {
      best = mser;
      bestStart = d;
    }
  }
  SteadyState r;
  r.start = std::max(earliest, bestStart * kBatch);
  if (r.start >= n) r.start = earliest;
  const std::size_t count = n - r.start;
  const std::vector<double> first(series.begin() + static_cast<long>(r.start),
                                  series.begin() + static_cast<long>(r.start + count / 2));
  const std::vector<double> second(series.begin() + static_cast<long>(r.start + count / 2), series.end());
  const auto a = particle::blockAverage(first, 0, 5);
  const auto b = particle::blockAverage(second, 0, 5);
  r.driftSigma = std::abs(a.mean - b.mean) / std::sqrt(a.sem * a.sem + b.sem * b.sem);
  r.stationary = r.driftSigma < 3.0;
  return r;
}

SteadyWindow steadyWindow(const particle::ShearRunResult& run, int blocks, double rate,
                          const particle::SystemParams& system) {
  const auto& stress = run.series["stress_xy"];
  const auto firstUser = static_cast<std::size_t>(run.stages.front().firstSample);
  SteadyWindow w;
  w.judgement = detectSteadyState(stress, firstUser);
  w.stage = particle::summarizeWindow(run.series, w.judgement.start, stress.size() - w.judgement.start,
                                      blocks, rate, system);
  w.stage.steps = run.steps;
  w.stage.wallSeconds = run.wallSeconds;
  w.stage.nsPerParticleStep = run.nsPerParticleStep;
  w.startStrain = run.series.strain[w.judgement.start];
  return w;
}

}  // namespace rheoband::coupling
