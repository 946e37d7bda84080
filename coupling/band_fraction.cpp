#include "coupling/band_fraction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace rheoband::coupling {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

double meanOfShare(std::vector<double> sorted, double share, bool top) {
  std::sort(sorted.begin(), sorted.end());
  const auto n = sorted.size();
  const auto k = std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(share * static_cast<double>(n))));
  const std::size_t count = std::min(k, n);
  double s = 0.0;
  for (std::size_t i = 0; i < count; ++i) s += top ? sorted[n - 1 - i] : sorted[i];
  return s / static_cast<double>(count);
}


std::vector<double> meanProfile(const std::vector<std::vector<double>>& windows,
                                const std::vector<std::size_t>& pick) {
  const std::size_t bins = windows.front().size();
  std::vector<double> sum(bins, 0.0), count(bins, 0.0);
  for (std::size_t p : pick) {
    for (std::size_t b = 0; b < bins; ++b) {
      if (!std::isfinite(windows[p][b])) continue;
      sum[b] += windows[p][b];
      count[b] += 1.0;
    }
  }
  std::vector<double> m(bins);
  for (std::size_t b = 0; b < bins; ++b) m[b] = count[b] > 0 ? sum[b] / count[b] : kNan;
  return m;
}

}  // namespace

double sampleStdDev(const std::vector<double>& v) {
  if (v.size() < 2) return kNan;
  double m = 0.0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

void thresholdFractionOfProfile(const std::vector<double>& g, double length, const ThresholdOptions& options,
                                double& fraction, double& gLow, double& gHigh) {
  std::vector<double> finite;
  for (double v : g) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  if (finite.size() != g.size() || g.size() < 4) {
    throw std::invalid_argument("threshold fraction: the profile needs at least 4 bins, all finite");
  }
  gLow = meanOfShare(finite, options.lowShare, false);
  gHigh = meanOfShare(finite, options.highShare, true);
  const double mid = 0.5 * (gLow + gHigh);
  const std::size_t n = g.size();
  const double dy = length / static_cast<double>(n);
  double above = 0.0;  // length with g > mid, g linear between neighbouring bin centres (periodic)
  for (std::size_t i = 0; i < n; ++i) {
    const double a = g[i] - mid, b = g[(i + 1) % n] - mid;
    if (a > 0 && b > 0) {
      above += dy;
    } else if (a > 0 || b > 0) {
      const double pos = a > 0 ? a : b;
      above += dy * pos / (std::abs(a) + std::abs(b));
    }
  }
  fraction = above / length;
}

ThresholdFraction thresholdFraction(const std::vector<std::vector<double>>& centredWindows, double length,
                                    const ThresholdOptions& options) {
  if (centredWindows.empty()) throw std::invalid_argument("threshold fraction: no windows");
  ThresholdFraction r;
  r.windows = static_cast<int>(centredWindows.size());
  std::vector<std::size_t> all(centredWindows.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  const std::vector<double> mean = meanProfile(centredWindows, all);
  thresholdFractionOfProfile(mean, length, options, r.fraction, r.gLow, r.gHigh);
  double avg = 0.0;
  for (double v : mean) avg += v;
  avg /= static_cast<double>(mean.size());
  std::vector<double> f, lo, hi, contrast;
  if (centredWindows.size() > 1) {
    std::mt19937_64 rng(options.seed);
    std::uniform_int_distribution<std::size_t> pickOne(0, centredWindows.size() - 1);
    std::vector<std::size_t> pick(centredWindows.size());
    for (int s = 0; s < options.resamples; ++s) {
      for (auto& p : pick) p = pickOne(rng);
      double fs = 0, ls = 0, hs = 0;
      thresholdFractionOfProfile(meanProfile(centredWindows, pick), length, options, fs, ls, hs);
      f.push_back(fs);
      lo.push_back(ls);
      hi.push_back(hs);
      contrast.push_back(hs - ls);
    }
    r.resamples = options.resamples;
  }
  r.fractionSem = sampleStdDev(f);
  r.gLowSem = sampleStdDev(lo);
  r.gHighSem = sampleStdDev(hi);
  r.contrastSem = sampleStdDev(contrast);
  const double c = r.gHigh - r.gLow;
  r.banded = c > options.minContrast * avg && std::isfinite(r.contrastSem) && c > 3.0 * r.contrastSem &&
             r.fraction >= options.minFraction && r.fraction <= 1.0 - options.minFraction;
  return r;
}

std::vector<std::vector<double>> centredWindowProfiles(const particle::FlowProfilesResult& profiles,
                                                       const particle::BandResult& bands, double length,
                                                       std::vector<double> particle::ProfileWindow::*field) {
  if (bands.fits.size() != profiles.windows.size()) {
    throw std::invalid_argument("centred windows: band fits and profile windows differ in number");
  }
  const std::size_t bins = profiles.y.size();
  const double dy = length / static_cast<double>(bins);
  const auto nb = static_cast<long long>(bins);
  std::vector<std::vector<double>> out;
  for (std::size_t p = 0; p < profiles.windows.size(); ++p) {
    // the same shift as particle::BandAnalysis::result()
    const auto centreBin = static_cast<long long>(std::floor(bands.fits[p].centre / dy));
    const long long shift = nb / 2 - centreBin;
    std::vector<double> w(bins, kNan);
    for (std::size_t b = 0; b < bins; ++b) {
      const auto to = static_cast<std::size_t>(((static_cast<long long>(b) + shift) % nb + nb) % nb);
      w[to] = (profiles.windows[p].*field)[b];
    }
    out.push_back(std::move(w));
  }
  return out;
}

}  // namespace rheoband::coupling
