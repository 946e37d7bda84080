#include "particle/block_average.hpp"

#include <cmath>
#include <limits>

namespace rheoband::particle {

MeanSem blockAverage(const std::vector<double>& series, std::size_t first, int blocks) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (first >= series.size() || blocks < 2) return {kNaN, kNaN};
  const std::size_t n = series.size() - first;
  const std::size_t perBlock = n / static_cast<std::size_t>(blocks);
  if (perBlock == 0) return {kNaN, kNaN};
  const std::size_t start = series.size() - perBlock * static_cast<std::size_t>(blocks);
  std::vector<double> means(static_cast<std::size_t>(blocks), 0.0);
  for (int b = 0; b < blocks; ++b) {
    double sum = 0.0;
    for (std::size_t k = 0; k < perBlock; ++k) sum += series[start + b * perBlock + k];
    means[static_cast<std::size_t>(b)] = sum / static_cast<double>(perBlock);
  }
  double mean = 0.0;
  for (double m : means) mean += m;
  mean /= blocks;
  double var = 0.0;
  for (double m : means) var += (m - mean) * (m - mean);
  var /= (blocks - 1);
  return {mean, std::sqrt(var / blocks)};
}

}  // namespace rheoband::particle
