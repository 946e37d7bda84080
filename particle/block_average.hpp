#pragma once
// Means with standard errors from block averages: the series is cut into `blocks` equal
// consecutive blocks (a remainder at the start is dropped), sem = sd(block means) / sqrt(blocks).
// Blocks longer than the correlation time make the block means independent.
#include <cstddef>
#include <vector>

namespace rheoband::particle {

struct MeanSem {
  double mean;
  double sem;
};

MeanSem blockAverage(const std::vector<double>& series, std::size_t first, int blocks);

}  // namespace rheoband::particle
