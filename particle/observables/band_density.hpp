#pragma once
// Plateau densities of the two bands of a banded run, and how they evolve with strain.
//
// Input: per strain window, the local-rate and area-fraction profiles, both centred the same way
// (the band centre on the middle bin; coupling/band_fraction.hpp centres them). The plateau bins
// are those of the threshold fraction's plateau rates: over the mean centred rate profile of all
// windows, the lowest `lowShare` of the bins are the slow band's plateau and the highest
// `highShare` the fast band's (at least two bins each), so the interfaces stay out of both.
//
// Per window, each band's density is the mean area fraction over its plateau bins. Over the
// windows: the mean with its standard error (windows as independent blocks, sd / sqrt(windows)),
// and the least-squares slope against the window's end strain with its standard error
// (residual variance over windows - 2). A band counts as drifting when |slope| exceeds
// `driftSigma` of its standard errors: a run whose fast band still dilates shows as one.
#include <cstddef>
#include <vector>

namespace rheoband::particle {

struct BandDensityOptions {
  double lowShare = 0.25, highShare = 0.10;
  double driftSigma = 3.0;
};

struct DensityTrend {
  double mean = 0.0, sem = 0.0;        // over the windows (sem NaN below two windows)
  double slope = 0.0, slopeSem = 0.0;  // d(area fraction) / d(strain) (sem NaN below three windows)
  double change = 0.0;                 // slope x (last - first window end strain)
  bool drifting = false;
};

struct BandDensityWindow {
  double strainEnd = 0.0;
  double phiLow = 0.0, phiHigh = 0.0, phiMean = 0.0;  // slow band, fast band, whole height
  double normalLow = 0.0, normalHigh = 0.0;           // -sigma_yy (NaN without the profile)
  double cavityLow = 0.0, cavityHigh = 0.0;           // cavity fraction (NaN without it)
  double materialLow = 0.0, materialHigh = 0.0;       // phi / (1 - cavity fraction)
};

// Optional centred profiles of a window (empty: not measured).
struct BandWindowExtras {
  std::vector<double> normalStress, cavityFraction;
};

struct BandDensityResult {
  DensityTrend low, high;  // slow band, fast band
  bool hasNormalStress = false, hasCavities = false;  // in every window
  DensityTrend normalLow, normalHigh, cavityLow, cavityHigh, materialLow, materialHigh;
  double phiMean = 0.0;    // mean area fraction over all bins and windows
  std::vector<std::size_t> lowBins, highBins;  // the plateau bins (centred indices), ascending
  std::vector<BandDensityWindow> windows;
};

class BandDensities {
 public:
  explicit BandDensities(BandDensityOptions options = {});
  // One strain window: its end strain and its centred profiles (equal bins, same count always).
  void addWindow(double strainEnd, const std::vector<double>& centredRate,
                 const std::vector<double>& centredAreaFraction, const BandWindowExtras& extras = {});
  BandDensityResult result() const;

 private:
  BandDensityOptions options_;
  std::vector<double> strainEnd_;
  std::vector<std::vector<double>> rate_, area_;
  std::vector<BandWindowExtras> extras_;
};

// Mean, standard error, slope against x and its standard error of y (the trend of one band).
DensityTrend densityTrend(const std::vector<double>& x, const std::vector<double>& y, double driftSigma);

}  // namespace rheoband::particle
