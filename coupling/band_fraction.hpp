#pragma once
// A model-free fluid (band) fraction for profiles whose interfaces are too wide for the tanh-pair
// fit: the share of the height where the centred, time-averaged local rate exceeds the mid-point
// of its two plateau rates.
//
//   g_low  = mean of the lowest 25 % of the bins of the centred mean profile,
//   g_high = mean of the highest 10 % of the bins (at least two),
//   fraction = length of {y : g(y) > (g_low + g_high)/2} / L, with g linear between bin centres
//              (periodic), so the fraction is not quantised to whole bins.
//
// Errors: a bootstrap over the time windows (the per-window centred profiles are resampled with
// replacement and everything above recomputed; the standard deviation over resamples). The
// profile counts as banded, as in the tanh-pair criteria, when g_high - g_low exceeds both
// 0.5 mean(g) and three of its bootstrap errors and the fraction lies in [0.05, 0.95].
// For an exact tanh pair with interfaces much narrower than both bands the fraction is 2h/L.
#include <cstdint>
#include <vector>

#include "particle/observables/band_analysis.hpp"
#include "particle/observables/flow_profiles.hpp"

namespace rheoband::coupling {

// Sample standard deviation (n - 1); NaN below two values.
double sampleStdDev(const std::vector<double>& v);

struct ThresholdFraction {
  double fraction = 0.0, fractionSem = 0.0;
  double gLow = 0.0, gLowSem = 0.0, gHigh = 0.0, gHighSem = 0.0;
  double contrastSem = 0.0;
  int windows = 0, resamples = 0;
  bool banded = false;
};

struct ThresholdOptions {
  double lowShare = 0.25, highShare = 0.10;
  double minContrast = 0.5, minFraction = 0.05;
  int resamples = 200;
  std::uint64_t seed = 1;
};

// One profile (equal bins over the period `length`): the plateau rates and the fraction above
// their mid-point.
void thresholdFractionOfProfile(const std::vector<double>& g, double length, const ThresholdOptions& options,
                                double& fraction, double& gLow, double& gHigh);

// Per-window profiles, already centred (same bins); bootstrap errors over the windows.
ThresholdFraction thresholdFraction(const std::vector<std::vector<double>>& centredWindows, double length,
                                    const ThresholdOptions& options = {});

// The per-window local-rate profiles (or another per-bin field of the windows, e.g.
// &ProfileWindow::areaFraction) shifted exactly as the band analysis centralises them (each
// window's band centre from its tanh-pair fit onto the middle bin).
std::vector<std::vector<double>> centredWindowProfiles(
    const particle::FlowProfilesResult& profiles, const particle::BandResult& bands, double length,
    std::vector<double> particle::ProfileWindow::*field = &particle::ProfileWindow::localRate);

}  // namespace rheoband::coupling
