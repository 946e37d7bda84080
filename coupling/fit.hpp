#pragma once
// Step 2 of the main job: weighted least-squares fits of constitutive forms to a measured flow
// curve, with covariances, goodness of fit, model comparison and the unstable window where
// d sigma / d gdot < 0 (docs/fitting.md). `rheoband fit` is runFit; the continuum solver reads the
// chosen curve back through loadFittedCurve.
#include <Eigen/Dense>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "continuum/equal_area.hpp"
#include "coupling/fit_models.hpp"
#include "coupling/scene.hpp"
#include "coupling/summary.hpp"

namespace rheoband::coupling {

struct FitOptions {
  std::vector<std::string> models = flowModelNames();
  // Each standard error is raised to at least this fraction of max(|stress|, 1e-9 max|stress|):
  // block-average errors below 0.1 % are not credible and zeros would give infinite weights.
  double semFloorRelative = 1e-3;
  bool scaleCovariance = false;  // multiply (J^T W J)^-1 by the reduced chi-squared
  bool requireWindow = false;    // fail unless the best non-monotonic model has a window
  int draws = 2000;              // parametric resamples for the window's uncertainty
  std::uint64_t seed = 20261214;
  int starts = 5;  // Levenberg-Marquardt runs from the best initial guesses
  // The window is searched in [min rate / f, max rate * f].
  double windowExtrapolation = 10.0;
};

// Reads fit.models (comma-separated names), fit.sem_floor, fit.scale_covariance,
// fit.require_window, fit.draws, fit.seed, fit.starts, fit.window_extrapolation.
FitOptions fitOptionsFromScene(const Scene& scene);

// A connected interval where the slope is negative. An end that is the search bound, not a root
// of the slope, is `open`.
using UnstableWindow = continuum::DecreasingInterval;

// The widest (in log gdot) interval of negative slope inside [lo, hi] among those that overlap
// [overlapLo, overlapHi] (the measured rates: a window wholly outside them is extrapolation),
// located on a log grid of `gridPoints` by continuum::decreasingIntervals, its ends bisected to
// the last bit. Windows narrower than the grid spacing can be missed.
std::optional<UnstableWindow> findUnstableWindow(
    const std::function<double(double)>& slope, double lo, double hi, int gridPoints = 400,
    double overlapLo = 0.0, double overlapHi = std::numeric_limits<double>::infinity());

// The window of the best-fit parameters with its spread over parametric resamples.
// A window of the best fit counts as supported by the data when at least this fraction of the
// parameter sets drawn from the covariance has one too.
inline constexpr double kMinWindowSupport = 0.5;

struct WindowEstimate {
  UnstableWindow best;  // at the best-fit parameters
  double lowSem = 0.0;  // standard deviation of `low` over resamples that have a window
  double highSem = 0.0;
  double lowQuantiles[3] = {};  // 16 %, 50 %, 84 % over those resamples
  double highQuantiles[3] = {};
  double resampledLowMean = 0.0;
  double resampledHighMean = 0.0;
  double fractionWithWindow = 0.0;  // of all resamples
  int draws = 0;
};

struct ModelFit {
  std::string model;
  Eigen::VectorXd parameters;
  Eigen::MatrixXd covariance;  // of `parameters` (physical, not log), as reported
  // Parameters that ran to a bound of their constraint; held fixed (zero rows and columns).
  std::vector<bool> atBound;
  double chi2 = 0.0;
  int dof = 0;
  double reducedChi2 = 0.0;
  double aic = 0.0;   // chi2 + 2k (Gaussian errors with known variances, constant dropped)
  double aicc = 0.0;  // aic + 2k(k+1)/(N-k-1); +inf when N = k+1
  double bic = 0.0;   // chi2 + k ln N
  double conditionNumber = 0.0;  // of the column-equilibrated weighted Jacobian
  bool converged = false;
  int iterations = 0;
  Eigen::VectorXd fitted;     // model stress at each rate
  Eigen::VectorXd residuals;  // (stress - model) / floored sem
  std::optional<WindowEstimate> window;
};

// The points as the fit sees them, in file order, with the floored standard errors.
Eigen::VectorXd flooredSem(const std::vector<FlowPoint>& points, double semFloorRelative);

// One model, multi-start Levenberg-Marquardt. Throws std::invalid_argument when there are fewer
// than k + 1 points.
ModelFit fitModel(const FlowModel& model, const std::vector<FlowPoint>& points,
                  const FitOptions& options, bool withWindow = true);

struct FitReport {
  std::vector<FlowPoint> points;
  std::vector<ModelFit> fits;  // in the order of options.models
  std::string selection;       // "aicc", or "aic" when some model has N = k + 1
  std::string best;
  std::string bestNonMonotonic;  // empty when no non-monotonic form was fitted
  double windowSearchLow = 0.0;
  double windowSearchHigh = 0.0;
};

FitReport fitFlowCurve(const std::vector<FlowPoint>& points, const FitOptions& options);

// Parses a flow-curve summary ({"points": [{"rate", "stress_xy": {"mean", "sem"}}, ...]});
// `origin` names the file in error messages.
std::vector<FlowPoint> parseFlowCurve(const Json& summary, const std::string& origin);
// DIR/summary.json, or the file itself when `path` names a file.
std::vector<FlowPoint> readFlowCurve(const std::string& path);

Json fitSummaryJson(const FitReport& report, const FitOptions& options, const Json& echoPoints);
// {"model", "parameters", "covariance", "parameter_names", ...} of one fit, for the continuum.
Json flowCurveJson(const FitReport& report, const ModelFit& fit);

// The whole command: reads FLOWCURVE_DIR/summary.json, fits, checks, and only then writes
// OUT/summary.json and OUT/flow_curve.json (best non-monotonic model, else the best model).
FitReport runFit(const std::string& flowCurveDir, const std::string& outDir,
                 const FitOptions& options);

// A fitted flow curve as the continuum solver needs it. The forms are defined for gdot > 0;
// the curve is extended as an odd function, stress(-g) = -stress(g), slope(-g) = slope(g).
class FittedCurve {
 public:
  FittedCurve(const std::string& model, Eigen::VectorXd parameters,
              Eigen::MatrixXd covariance = {});
  double stress(double rate) const;
  double slope(double rate) const;
  const std::string& model() const { return model_; }
  std::vector<std::string> parameterNames() const { return form_->parameterNames(); }
  const Eigen::VectorXd& parameters() const { return parameters_; }
  const Eigen::MatrixXd& covariance() const { return covariance_; }
  std::optional<UnstableWindow> unstableWindow(double lo, double hi) const;
  // The rates the curve was fitted on ("rate_range" of the file; [0, inf) when absent).
  std::pair<double, double> rateRange() const { return rateRange_; }
  void setRateRange(double lo, double hi) { rateRange_ = {lo, hi}; }
  std::map<std::string, double> parameterMap() const;
  // `draws` curves with parameters drawn from N(parameters, covariance) (log-normal for the
  // positive ones, as in the fit), reproducible from `seed`, for propagating fit errors.
  std::vector<FittedCurve> resample(int draws, std::uint64_t seed) const;

 private:
  std::string model_;
  const FlowModel* form_;
  Eigen::VectorXd parameters_;
  Eigen::MatrixXd covariance_;
  std::pair<double, double> rateRange_{0.0, std::numeric_limits<double>::infinity()};
};

// Reads a flow_curve.json (or DIR/flow_curve.json) written by runFit. Errors (missing file,
// unknown model, missing or non-finite parameter) are one-line std::invalid_argument.
std::unique_ptr<FittedCurve> loadFittedCurve(const std::string& path);

}  // namespace rheoband::coupling
