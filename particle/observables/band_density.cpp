#include "particle/observables/band_density.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace rheoband::particle {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

double meanOver(const std::vector<double>& v, const std::vector<std::size_t>& bins) {
  double s = 0.0, count = 0.0;
  for (std::size_t b : bins) {
    if (!std::isfinite(v[b])) continue;
    s += v[b];
    count += 1.0;
  }
  return count > 0.0 ? s / count : kNan;
}

}  // namespace

DensityTrend densityTrend(const std::vector<double>& x, const std::vector<double>& y, double driftSigma) {
  DensityTrend t;
  const std::size_t n = y.size();
  if (n == 0 || x.size() != n) {
    throw std::invalid_argument("density trend: " + std::to_string(n) + " values against " +
                                std::to_string(x.size()) + " strains (need the same, at least one)");
  }
  const double count = static_cast<double>(n);
  double my = 0.0, mx = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    my += y[k];
    mx += x[k];
  }
  my /= count;
  mx /= count;
  t.mean = my;
  double syy = 0.0, sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    syy += (y[k] - my) * (y[k] - my);
    sxx += (x[k] - mx) * (x[k] - mx);
    sxy += (x[k] - mx) * (y[k] - my);
  }
  t.sem = n > 1 ? std::sqrt(syy / (count - 1.0) / count) : kNan;
  if (n > 1 && sxx > 0.0) {
    t.slope = sxy / sxx;
    t.change = t.slope * (x.back() - x.front());
    if (n > 2) {
      double ssr = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        const double r = y[k] - my - t.slope * (x[k] - mx);
        ssr += r * r;
      }
      t.slopeSem = std::sqrt(ssr / (count - 2.0) / sxx);
    } else {
      t.slopeSem = kNan;
    }
  } else {
    t.slope = kNan;
    t.slopeSem = kNan;
    t.change = kNan;
  }
  t.drifting = std::isfinite(t.slopeSem) && std::abs(t.slope) > driftSigma * t.slopeSem;
  return t;
}

BandDensities::BandDensities(BandDensityOptions options) : options_(options) {}

void BandDensities::addWindow(double strainEnd, const std::vector<double>& centredRate,
                              const std::vector<double>& centredAreaFraction,
                              const BandWindowExtras& extras) {
  if (centredRate.size() != centredAreaFraction.size() || centredRate.size() < 4 ||
      (!rate_.empty() && centredRate.size() != rate_.front().size())) {
    throw std::invalid_argument("band densities: a window needs rate and area-fraction profiles of the "
                                "same bins (at least 4), got " + std::to_string(centredRate.size()) +
                                " and " + std::to_string(centredAreaFraction.size()));
  }
  for (const auto* extra : {&extras.normalStress, &extras.cavityFraction}) {
    if (!extra->empty() && extra->size() != centredRate.size()) {
      throw std::invalid_argument("band densities: a window's normal-stress or cavity profile has " +
                                  std::to_string(extra->size()) + " bins for " +
                                  std::to_string(centredRate.size()));
    }
  }
  strainEnd_.push_back(strainEnd);
  rate_.push_back(centredRate);
  area_.push_back(centredAreaFraction);
  extras_.push_back(extras);
}

BandDensityResult BandDensities::result() const {
  BandDensityResult r;
  if (rate_.empty()) return r;
  const std::size_t bins = rate_.front().size();
  // the mean centred rate profile over all windows
  std::vector<double> mean(bins, 0.0), count(bins, 0.0);
  for (const auto& w : rate_) {
    for (std::size_t b = 0; b < bins; ++b) {
      if (!std::isfinite(w[b])) continue;
      mean[b] += w[b];
      count[b] += 1.0;
    }
  }
  std::vector<std::size_t> order;
  for (std::size_t b = 0; b < bins; ++b) {
    if (count[b] == 0.0) continue;
    mean[b] /= count[b];
    order.push_back(b);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return mean[a] < mean[b]; });
  const auto share = [&](double s) {
    return std::min(order.size(), std::max<std::size_t>(2, static_cast<std::size_t>(
                                                               std::lround(s * static_cast<double>(order.size())))));
  };
  r.lowBins.assign(order.begin(), order.begin() + static_cast<long>(share(options_.lowShare)));
  r.highBins.assign(order.end() - static_cast<long>(share(options_.highShare)), order.end());
  std::sort(r.lowBins.begin(), r.lowBins.end());
  std::sort(r.highBins.begin(), r.highBins.end());
  std::vector<std::size_t> all(bins);
  std::iota(all.begin(), all.end(), std::size_t{0});
  r.hasNormalStress = r.hasCavities = true;
  for (const auto& e : extras_) {
    r.hasNormalStress = r.hasNormalStress && !e.normalStress.empty();
    r.hasCavities = r.hasCavities && !e.cavityFraction.empty();
  }
  std::vector<double> low, high, normalLow, normalHigh, cavityLow, cavityHigh, materialLow, materialHigh;
  double phiSum = 0.0;
  for (std::size_t w = 0; w < rate_.size(); ++w) {
    BandDensityWindow bw;
    bw.strainEnd = strainEnd_[w];
    bw.phiLow = meanOver(area_[w], r.lowBins);
    bw.phiHigh = meanOver(area_[w], r.highBins);
    bw.phiMean = meanOver(area_[w], all);
    bw.normalLow = bw.normalHigh = bw.cavityLow = bw.cavityHigh = bw.materialLow = bw.materialHigh = kNan;
    if (r.hasNormalStress) {
      bw.normalLow = meanOver(extras_[w].normalStress, r.lowBins);
      bw.normalHigh = meanOver(extras_[w].normalStress, r.highBins);
    }
    if (r.hasCavities) {
      bw.cavityLow = meanOver(extras_[w].cavityFraction, r.lowBins);
      bw.cavityHigh = meanOver(extras_[w].cavityFraction, r.highBins);
      bw.materialLow = bw.phiLow / (1.0 - bw.cavityLow);
      bw.materialHigh = bw.phiHigh / (1.0 - bw.cavityHigh);
    }
    low.push_back(bw.phiLow);
    high.push_back(bw.phiHigh);
    normalLow.push_back(bw.normalLow);
    normalHigh.push_back(bw.normalHigh);
    cavityLow.push_back(bw.cavityLow);
    cavityHigh.push_back(bw.cavityHigh);
    materialLow.push_back(bw.materialLow);
    materialHigh.push_back(bw.materialHigh);
    phiSum += bw.phiMean;
    r.windows.push_back(bw);
  }
  r.phiMean = phiSum / static_cast<double>(rate_.size());
  r.low = densityTrend(strainEnd_, low, options_.driftSigma);
  r.high = densityTrend(strainEnd_, high, options_.driftSigma);
  if (r.hasNormalStress) {
    r.normalLow = densityTrend(strainEnd_, normalLow, options_.driftSigma);
    r.normalHigh = densityTrend(strainEnd_, normalHigh, options_.driftSigma);
  }
  if (r.hasCavities) {
    r.cavityLow = densityTrend(strainEnd_, cavityLow, options_.driftSigma);
    r.cavityHigh = densityTrend(strainEnd_, cavityHigh, options_.driftSigma);
    r.materialLow = densityTrend(strainEnd_, materialLow, options_.driftSigma);
    r.materialHigh = densityTrend(strainEnd_, materialHigh, options_.driftSigma);
  }
  return r;
}

}  // namespace rheoband::particle
