#pragma once
// Band analysis of a local-shear-rate profile g(y) on the periodic interval [0, L): a fit of the
// periodic tanh pair
//   g(y) = g_lo + (g_hi - g_lo)/2 [tanh((y - y1)/w) - tanh((y - y2)/w)],  y1,2 = c -/+ h,
// (summed over the images y + mL, m = -1, 0, 1, so the model is smooth across the boundary) by
// Levenberg-Marquardt (particle/least_squares.hpp). The fluid (fast) band is centred at c and 2h wide; w is the interface
// width. Uncertainties come from the covariance of the fit: weighted by the profile's standard
// errors when given (inflated by chi2/dof when that exceeds 1), else from the residual scatter.
//
// A profile counts as banded when the fit converged, the contrast g_hi - g_lo exceeds both
// minContrast * mean(g) and three of its standard errors, the fluid fraction lies inside
// [minFraction, 1 - minFraction] and w < L/4.
#include <cstddef>
#include <vector>

#include "particle/observables/flow_profiles.hpp"

namespace rheoband::particle {

struct BandOptions {
  double minContrast = 0.5;
  double minFraction = 0.05;
  int maxEvaluations = 2000;  // of the residuals by the least-squares solver
};

struct TanhPairFit {
  double gLow = 0.0, gHigh = 0.0, centre = 0.0, halfWidth = 0.0, interfaceWidth = 0.0;
  double gLowSem = 0.0, gHighSem = 0.0, centreSem = 0.0, halfWidthSem = 0.0,
         interfaceWidthSem = 0.0;
  double fluidFraction = 0.0, fluidFractionSem = 0.0;  // 2h / L
  double solidFraction = 0.0, solidFractionSem = 0.0;  // 1 - 2h / L
  double chi2 = 0.0;
  int dof = 0;
  bool converged = false;
  bool banded = false;
};

// Fits one profile; `sem` may be empty (unweighted fit). y are bin centres in [0, length).
TanhPairFit fitTanhPair(const std::vector<double>& y, const std::vector<double>& g,
                        const std::vector<double>& sem, double length,
                        const BandOptions& options = {});

// The model itself, for tests and plots.
double tanhPair(double y, double gLow, double gHigh, double centre, double halfWidth,
                double width, double length);

struct BandResult {
  std::vector<double> time;             // one entry per profile added
  std::vector<double> centre;           // band centre, unwrapped across the periodic boundary
  std::vector<double> centreSem;
  std::vector<TanhPairFit> fits;
  double bandedFraction = 0.0;          // share of profiles judged banded
  // The profiles shifted so that each band centre sits at L/2, averaged ("centralised" as in the
  // paper), and the fit of that mean profile: the widths and interface to report.
  std::vector<double> centredY, centredRate, centredRateSem;
  TanhPairFit centredFit;
};

class BandAnalysis {
 public:
  explicit BandAnalysis(BandOptions options = {});
  void addProfile(double time, const std::vector<double>& y, const std::vector<double>& rate,
                  const std::vector<double>& sem, double length);
  // Every window of a profiles result, in order (time = the window's end).
  void addWindows(const FlowProfilesResult& profiles, double length);
  BandResult result() const;

 private:
  BandOptions options_;
  double length_ = 0.0;
  std::vector<double> y_;
  std::vector<std::vector<double>> rates_;
  BandResult series_;
};

}  // namespace rheoband::particle
