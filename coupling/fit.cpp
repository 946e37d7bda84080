#include "coupling/fit.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

#include "particle/least_squares.hpp"

namespace rheoband::coupling {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Standard normals from a fixed generator and Box-Muller, so that resamples are the same on
// every standard library (std::normal_distribution is implementation-defined).
class NormalSource {
 public:
  explicit NormalSource(std::uint64_t seed) : engine_(seed) {}
  double operator()() {
    if (hasSpare_) {
      hasSpare_ = false;
      return spare_;
    }
    const double u1 = uniformOpen();
    const double u2 = uniformOpen();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
    hasSpare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * u2);
  }

 private:
  double uniformOpen() {  // in (0, 1)
    return (static_cast<double>(engine_() >> 11) + 0.5) * 0x1.0p-53;
  }
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool hasSpare_ = false;
};

// The fit works in internal coordinates: log(theta) for positive parameters,
// log(theta / (u - theta)) for positive ones bounded by u, theta otherwise.
VectorXd toInternal(const FlowModel& model, const VectorXd& theta) {
  const auto pos = model.positive();
  const auto up = model.upperBounds();
  VectorXd p = theta;
  for (Eigen::Index j = 0; j < p.size(); ++j) {
    const auto jj = static_cast<std::size_t>(j);
    if (!pos[jj]) continue;
    p(j) = std::isfinite(up[jj]) ? std::log(theta(j) / (up[jj] - theta(j))) : std::log(theta(j));
  }
  return p;
}
VectorXd toPhysical(const FlowModel& model, const VectorXd& p) {
  const auto pos = model.positive();
  const auto up = model.upperBounds();
  VectorXd theta = p;
  for (Eigen::Index j = 0; j < p.size(); ++j) {
    const auto jj = static_cast<std::size_t>(j);
    if (!pos[jj]) continue;
    theta(j) = std::isfinite(up[jj]) ? up[jj] / (1.0 + std::exp(-p(j))) : std::exp(p(j));
  }
  return theta;
}
// d theta / d p, diagonal.
VectorXd internalJacobian(const FlowModel& model, const VectorXd& theta) {
  const auto pos = model.positive();
  const auto up = model.upperBounds();
  VectorXd d = VectorXd::Ones(theta.size());
  for (Eigen::Index j = 0; j < d.size(); ++j) {
    const auto jj = static_cast<std::size_t>(j);
    if (!pos[jj]) continue;
    d(j) = std::isfinite(up[jj]) ? theta(j) * (1.0 - theta(j) / up[jj]) : theta(j);
  }
  return d;
}

// Whitened residuals r_i = (model_i - stress_i) / sigma_i and their Jacobian in physical
// parameters. Returns false when anything is not finite (an overflowing trial step).
bool evaluate(const FlowModel& model, const std::vector<FlowPoint>& pts, const VectorXd& sigma,
              const VectorXd& theta, VectorXd& r, MatrixXd* jac) {
  const auto n = static_cast<Eigen::Index>(pts.size());
  r.resize(n);
  if (jac) jac->resize(n, theta.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& p = pts[static_cast<std::size_t>(i)];
    r(i) = (model.stress(p.rate, theta) - p.stress) / sigma(i);
    if (jac) jac->row(i) = model.gradient(p.rate, theta).transpose() / sigma(i);
  }
  if (!r.allFinite()) return false;
  return !jac || jac->allFinite();
}

double chi2Of(const FlowModel& model, const std::vector<FlowPoint>& pts, const VectorXd& sigma,
              const VectorXd& theta) {
  VectorXd r;
  if (!theta.allFinite() || !evaluate(model, pts, sigma, theta, r, nullptr)) return kInf;
  return r.squaredNorm();
}

struct LmResult {
  VectorXd theta;
  double chi2 = kInf;
  bool converged = false;
  int iterations = 0;
};

// Levenberg-Marquardt (particle/least_squares.hpp) in the internal coordinates p: the whitened
// residuals of theta(p) and their Jacobian J_theta diag(d theta / d p).
LmResult levenbergMarquardt(const FlowModel& model, const std::vector<FlowPoint>& pts,
                            const VectorXd& sigma, const VectorXd& theta0) {
  auto residuals = [&](const VectorXd& p, VectorXd& r) {
    const VectorXd theta = toPhysical(model, p);
    return theta.allFinite() && evaluate(model, pts, sigma, theta, r, nullptr);
  };
  auto jacobian = [&](const VectorXd& p, MatrixXd& j) {
    const VectorXd theta = toPhysical(model, p);
    VectorXd r;
    evaluate(model, pts, sigma, theta, r, &j);
    j = j * internalJacobian(model, theta).asDiagonal();
  };
  const auto solution = particle::leastSquares(residuals, jacobian, toInternal(model, theta0),
                                               static_cast<int>(pts.size()));
  LmResult res;
  res.theta = toPhysical(model, solution.x);
  res.chi2 = chi2Of(model, pts, sigma, res.theta);
  res.converged = solution.converged;
  res.iterations = solution.iterations;
  return res;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  if (i + 1 >= v.size()) return v.back();
  const double f = pos - static_cast<double>(i);
  return v[i] * (1.0 - f) + v[i + 1] * f;
}

void meanStd(const std::vector<double>& v, double& mean, double& sd) {
  mean = kNaN;
  sd = kNaN;
  if (v.empty()) return;
  double s = 0.0;
  for (double x : v) s += x;
  mean = s / static_cast<double>(v.size());
  if (v.size() < 2) return;
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
}

// A square root of a covariance for sampling: Cholesky, or the eigen-decomposition with negative
// eigenvalues (round-off of a near-singular matrix) set to zero.
MatrixXd samplingFactor(const MatrixXd& c) {
  Eigen::LLT<MatrixXd> llt(c);
  if (llt.info() == Eigen::Success) return llt.matrixL();
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(c);
  return es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

std::vector<VectorXd> resampleParameters(const FlowModel& model, const VectorXd& theta,
                                         const MatrixXd& cov, int draws, std::uint64_t seed) {
  std::vector<VectorXd> out;
  if (draws <= 0 || cov.size() == 0 || !cov.allFinite()) return out;
  const VectorXd t = internalJacobian(model, theta);
  VectorXd tInv(t.size());
  for (Eigen::Index j = 0; j < t.size(); ++j)
    tInv(j) = cov(j, j) == 0.0 ? 0.0 : 1.0 / t(j);  // held fixed (at a bound)
  const MatrixXd covInternal = tInv.asDiagonal() * cov * tInv.asDiagonal();
  const MatrixXd l = samplingFactor(covInternal);
  const VectorXd p0 = toInternal(model, theta);
  NormalSource normal(seed);
  VectorXd z(theta.size());
  out.reserve(static_cast<std::size_t>(draws));
  for (int k = 0; k < draws; ++k) {
    for (Eigen::Index j = 0; j < z.size(); ++j) z(j) = normal();
    out.push_back(toPhysical(model, p0 + l * z));
  }
  return out;
}

std::optional<WindowEstimate> estimateWindow(const FlowModel& model, const VectorXd& theta,
                                             const MatrixXd& cov, double lo, double hi,
                                             double dataLo, double dataHi, int draws,
                                             std::uint64_t seed) {
  constexpr int kGrid = 400;
  const auto best = findUnstableWindow([&](double g) { return model.slope(g, theta); }, lo, hi,
                                       kGrid, dataLo, dataHi);
  if (!best) return std::nullopt;
  WindowEstimate w;
  w.best = *best;
  std::vector<double> lows;
  std::vector<double> highs;
  const auto samples = resampleParameters(model, theta, cov, draws, seed);
  for (const auto& s : samples) {
    const auto win = findUnstableWindow([&](double g) { return model.slope(g, s); }, lo, hi, kGrid,
                                        dataLo, dataHi);
    if (!win) continue;
    lows.push_back(win->low);
    highs.push_back(win->high);
  }
  w.draws = static_cast<int>(samples.size());
  w.fractionWithWindow =
      samples.empty() ? kNaN
                      : static_cast<double>(lows.size()) / static_cast<double>(samples.size());
  meanStd(lows, w.resampledLowMean, w.lowSem);
  meanStd(highs, w.resampledHighMean, w.highSem);
  const double qs[3] = {0.15865525393145707, 0.5, 0.8413447460685429};
  for (int k = 0; k < 3; ++k) {
    w.lowQuantiles[k] = quantile(lows, qs[k]);
    w.highQuantiles[k] = quantile(highs, qs[k]);
  }
  return w;
}

Json number(double x) {
  return std::isfinite(x) ? Json(x) : Json(nullptr);
}

Json matrixJson(const MatrixXd& m) {
  Json rows = Json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    Json row = Json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(number(m(i, j)));
    rows.push_back(row);
  }
  return rows;
}

Json windowJson(const std::optional<WindowEstimate>& w) {
  if (!w) return nullptr;
  Json j;
  auto end = [](double value, double sem, double mean, const double* q, bool open) {
    Json e = meanSem(value, sem);
    e["resampled_mean"] = number(mean);
    e["p16"] = number(q[0]);
    e["p50"] = number(q[1]);
    e["p84"] = number(q[2]);
    e["open"] = open;
    return e;
  };
  j["low"] = end(w->best.low, w->lowSem, w->resampledLowMean, w->lowQuantiles, w->best.lowOpen);
  j["high"] =
      end(w->best.high, w->highSem, w->resampledHighMean, w->highQuantiles, w->best.highOpen);
  j["fraction_of_draws_with_window"] = number(w->fractionWithWindow);
  j["supported"] = w->draws > 0 ? Json(w->fractionWithWindow >= kMinWindowSupport) : Json(nullptr);
  j["draws"] = w->draws;
  return j;
}

std::string describeInterval(double lo, double hi) {
  return fmt::format("[{:.6g}, {:.6g}]", lo, hi);
}

}  // namespace

// ------------------------------------------------------------------------ options

FitOptions fitOptionsFromScene(const Scene& scene) {
  // knownSceneKeys admits any fit.* key; the fit checks its own so that a typo is an error.
  static const std::vector<std::string> kKeys = {
      "models", "sem_floor", "scale_covariance", "require_window",
      "draws",  "seed",      "starts",           "window_extrapolation"};
  if (const auto* table = scene.table()["fit"].as_table()) {
    for (const auto& [key, value] : *table) {
      if (std::find(kKeys.begin(), kKeys.end(), key.str()) == kKeys.end())
        throw std::invalid_argument(fmt::format("scene key fit.{} is unknown; allowed: fit.{}",
                                                key.str(), fmt::join(kKeys, ", fit.")));
    }
  }
  FitOptions o;
  if (scene.has("fit.models")) {
    const std::string list = scene.string("fit.models", "");
    o.models.clear();
    std::stringstream ss(list);
    std::string item;
    while (std::getline(ss, item, ',')) {
      const auto b = item.find_first_not_of(" \t");
      const auto e = item.find_last_not_of(" \t");
      if (b == std::string::npos) continue;
      item = item.substr(b, e - b + 1);
      if (std::find(flowModelNames().begin(), flowModelNames().end(), item) ==
          flowModelNames().end())
        throw std::invalid_argument(
            fmt::format("scene key fit.models = '{}' names the unknown model '{}'; allowed: {}",
                        list, item, fmt::join(flowModelNames(), ", ")));
      o.models.push_back(item);
    }
    if (o.models.empty())
      throw std::invalid_argument(fmt::format(
          "scene key fit.models = '{}' names no model; allowed: a comma-separated list of {}", list,
          fmt::join(flowModelNames(), ", ")));
  }
  o.semFloorRelative = scene.real("fit.sem_floor", o.semFloorRelative, halfOpen(0.0, 1.0));
  o.scaleCovariance = scene.boolean("fit.scale_covariance", o.scaleCovariance);
  o.requireWindow = scene.boolean("fit.require_window", o.requireWindow);
  o.draws = static_cast<int>(scene.integer("fit.draws", o.draws, closed(0, 1e6)));
  o.seed = static_cast<std::uint64_t>(
      scene.integer("fit.seed", static_cast<long long>(o.seed), atLeast(0)));
  o.starts = static_cast<int>(scene.integer("fit.starts", o.starts, closed(1, 1000)));
  o.windowExtrapolation =
      scene.real("fit.window_extrapolation", o.windowExtrapolation, atLeast(1.0));
  return o;
}

// ------------------------------------------------------------------------ window

std::optional<UnstableWindow> findUnstableWindow(const std::function<double(double)>& slope,
                                                 double lo, double hi, int gridPoints,
                                                 double overlapLo, double overlapHi) {
  if (!(lo > 0.0 && hi > lo) || gridPoints < 2) return std::nullopt;
  std::vector<double> g(static_cast<std::size_t>(gridPoints));
  const double llo = std::log(lo);
  const double lhi = std::log(hi);
  for (std::size_t i = 0; i < g.size(); ++i)
    g[i] = i == 0             ? lo
           : i + 1 == g.size() ? hi
                               : std::exp(llo + (lhi - llo) * static_cast<double>(i) /
                                                    static_cast<double>(gridPoints - 1));
  std::optional<UnstableWindow> best;
  double bestWidth = -1.0;
  for (const auto& w : continuum::decreasingIntervals(slope, g)) {
    const double width = std::log(w.high / w.low);
    if (width > bestWidth && w.high >= overlapLo && w.low <= overlapHi) {
      bestWidth = width;
      best = w;
    }
  }
  return best;
}

// ------------------------------------------------------------------------ fitting

VectorXd flooredSem(const std::vector<FlowPoint>& points, double semFloorRelative) {
  double sMax = 0.0;
  for (const auto& p : points) sMax = std::max(sMax, std::abs(p.stress));
  VectorXd s(static_cast<Eigen::Index>(points.size()));
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double floor = semFloorRelative * std::max(std::abs(points[i].stress), 1e-9 * sMax);
    s(static_cast<Eigen::Index>(i)) = std::max(points[i].sem, floor);
    if (!(s(static_cast<Eigen::Index>(i)) > 0.0))
      throw std::invalid_argument(fmt::format(
          "flow curve point {} (rate {}) has sem = {} and all stresses are zero: no weight can be "
          "given; a standard error > 0 is required",
          i, points[i].rate, points[i].sem));
  }
  return s;
}

namespace {
// Replicates at one rate (several seeds) do not constrain the shape: count distinct rates.
int distinctRates(const std::vector<FlowPoint>& points) {
  std::vector<double> r;
  r.reserve(points.size());
  for (const auto& p : points) r.push_back(p.rate);
  std::sort(r.begin(), r.end());
  return static_cast<int>(std::unique(r.begin(), r.end()) - r.begin());
}
void checkEnoughRates(const FlowModel& model, const std::vector<FlowPoint>& points) {
  const int k = model.parameterCount();
  const int d = distinctRates(points);
  if (d < k + 1)
    throw std::invalid_argument(fmt::format(
        "{} distinct rates are too few: model {} has {} parameters and needs at least {} rates", d,
        model.name(), k, k + 1));
}
}  // namespace

ModelFit fitModel(const FlowModel& model, const std::vector<FlowPoint>& points,
                  const FitOptions& options, bool withWindow) {
  const int k = model.parameterCount();
  const int n = static_cast<int>(points.size());
  checkEnoughRates(model, points);
  const VectorXd sigma = flooredSem(points, options.semFloorRelative);

  // Multi-start: rank all deterministic guesses by chi2, run LM from the best few.
  auto guesses = model.initialGuesses(points, sigma);
  std::vector<std::pair<double, std::size_t>> ranked;
  for (std::size_t i = 0; i < guesses.size(); ++i)
    ranked.emplace_back(chi2Of(model, points, sigma, guesses[i]), i);
  std::stable_sort(ranked.begin(), ranked.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  LmResult best;
  const auto runs = std::min<std::size_t>(ranked.size(), static_cast<std::size_t>(options.starts));
  for (std::size_t r = 0; r < runs; ++r) {
    if (!std::isfinite(ranked[r].first)) continue;
    const LmResult res = levenbergMarquardt(model, points, sigma, guesses[ranked[r].second]);
    if (res.chi2 < best.chi2) best = res;
  }
  if (!std::isfinite(best.chi2))
    throw std::runtime_error(
        fmt::format("fit of model {} did not reach a finite chi2", model.name()));

  ModelFit fit;
  fit.model = model.name();
  fit.parameters = best.theta;
  fit.chi2 = best.chi2;
  fit.converged = best.converged;
  fit.iterations = best.iterations;
  fit.dof = n - k;
  fit.reducedChi2 = fit.chi2 / fit.dof;
  fit.aic = fit.chi2 + 2.0 * k;
  fit.aicc = n - k - 1 > 0 ? fit.aic + 2.0 * k * (k + 1) / (n - k - 1) : kInf;
  fit.bic = fit.chi2 + k * std::log(static_cast<double>(n));

  VectorXd r;
  MatrixXd j;
  evaluate(model, points, sigma, fit.parameters, r, &j);
  fit.residuals = -r;
  fit.fitted.resize(n);
  for (int i = 0; i < n; ++i)
    fit.fitted(i) = model.stress(points[static_cast<std::size_t>(i)].rate, fit.parameters);

  // A constrained parameter that ran to its bound (a log-parameter sliding to 0, m at its upper
  // bound) no longer moves the residuals in its fit coordinate: a unit step of it changes the
  // whitened residuals by less than kBoundSensitivity. Its linearised error would be meaningless
  // (and it would dominate the resampling), so it is held fixed: covariance rows and columns 0.
  constexpr double kBoundSensitivity = 1e-6;
  const auto positive = model.positive();
  const VectorXd dTheta = internalJacobian(model, fit.parameters);
  fit.atBound.assign(static_cast<std::size_t>(k), false);
  std::vector<int> freeCols;
  for (int c = 0; c < k; ++c) {
    const bool bound = positive[static_cast<std::size_t>(c)] &&
                       !(j.col(c).norm() * std::abs(dTheta(c)) >= kBoundSensitivity);
    fit.atBound[static_cast<std::size_t>(c)] = bound;
    if (!bound) freeCols.push_back(c);
  }
  const auto kf = static_cast<Eigen::Index>(freeCols.size());
  MatrixXd jf(n, kf);
  for (Eigen::Index c = 0; c < kf; ++c) jf.col(c) = j.col(freeCols[static_cast<std::size_t>(c)]);

  // (J^T W J)^-1 in physical parameters, through the SVD of the column-equilibrated whitened
  // Jacobian so that parameters of very different magnitude do not spoil the inverse.
  MatrixXd cov = MatrixXd::Zero(k, k);
  fit.conditionNumber = 1.0;
  if (kf > 0) {
    VectorXd colScale(kf);
    for (Eigen::Index c = 0; c < kf; ++c) {
      const double norm = jf.col(c).norm();
      colScale(c) = norm > 0.0 ? 1.0 / norm : 1.0;
    }
    const MatrixXd js = jf * colScale.asDiagonal();
    Eigen::JacobiSVD<MatrixXd> svd(js, Eigen::ComputeThinV);
    const VectorXd& sv = svd.singularValues();
    fit.conditionNumber = sv(kf - 1) > 0.0 ? sv(0) / sv(kf - 1) : kInf;
    MatrixXd covFree(kf, kf);
    if (sv(kf - 1) > 0.0) {
      const MatrixXd& v = svd.matrixV();
      covFree = colScale.asDiagonal() *
                (v * sv.cwiseAbs2().cwiseInverse().asDiagonal() * v.transpose()) *
                colScale.asDiagonal();
    } else {
      covFree.setConstant(kNaN);  // not identifiable: reported as nulls
    }
    for (Eigen::Index a = 0; a < kf; ++a)
      for (Eigen::Index b = 0; b < kf; ++b)
        cov(freeCols[static_cast<std::size_t>(a)], freeCols[static_cast<std::size_t>(b)]) =
            covFree(a, b);
  }
  if (options.scaleCovariance) cov *= fit.reducedChi2;
  fit.covariance = cov;
  // A degenerate fit is not converged: a parameter at its bound, or a covariance of the free
  // parameters that is not positive definite (zero, singular or not finite).
  bool positiveDefinite = kf > 0;
  if (positiveDefinite) {
    MatrixXd covFree(kf, kf);
    for (Eigen::Index a = 0; a < kf; ++a)
      for (Eigen::Index b = 0; b < kf; ++b)
        covFree(a, b) = cov(freeCols[static_cast<std::size_t>(a)], freeCols[static_cast<std::size_t>(b)]);
    positiveDefinite = covFree.allFinite() && Eigen::LLT<MatrixXd>(covFree).info() == Eigen::Success;
  }
  const bool anyBound = std::find(fit.atBound.begin(), fit.atBound.end(), true) != fit.atBound.end();
  fit.converged = fit.converged && positiveDefinite && !anyBound;

  if (withWindow) {
    double gMin = kInf;
    double gMax = 0.0;
    for (const auto& p : points) {
      gMin = std::min(gMin, p.rate);
      gMax = std::max(gMax, p.rate);
    }
    fit.window =
        estimateWindow(model, fit.parameters, fit.covariance, gMin / options.windowExtrapolation,
                       gMax * options.windowExtrapolation, gMin, gMax, options.draws, options.seed);
  }
  return fit;
}

FitReport fitFlowCurve(const std::vector<FlowPoint>& points, const FitOptions& options) {
  if (options.models.empty()) throw std::invalid_argument("fit.models names no model");
  FitReport report;
  report.points = points;
  double gMin = kInf;
  double gMax = 0.0;
  for (const auto& p : points) {
    gMin = std::min(gMin, p.rate);
    gMax = std::max(gMax, p.rate);
  }
  report.windowSearchLow = gMin / options.windowExtrapolation;
  report.windowSearchHigh = gMax * options.windowExtrapolation;
  // Check every model's point count first so that the error names the data, not a half-done fit.
  for (const auto& name : options.models) checkEnoughRates(flowModel(name), points);
  for (const auto& name : options.models)
    report.fits.push_back(fitModel(flowModel(name), points, options));

  bool allAicc = true;
  for (const auto& f : report.fits) allAicc = allAicc && std::isfinite(f.aicc);
  report.selection = allAicc ? "aicc" : "aic";
  auto score = [&](const ModelFit& f) { return allAicc ? f.aicc : f.aic; };
  double bestScore = kInf;
  double bestNm = kInf;
  for (const auto& f : report.fits) {
    if (score(f) < bestScore) {
      bestScore = score(f);
      report.best = f.model;
    }
    if (flowModel(f.model).nonMonotonicForm() && score(f) < bestNm) {
      bestNm = score(f);
      report.bestNonMonotonic = f.model;
    }
  }
  if (options.requireWindow) {
    if (report.bestNonMonotonic.empty())
      throw std::invalid_argument(fmt::format(
          "fit.require_window = true needs a non-monotonic model in fit.models (given: {})",
          fmt::join(options.models, ", ")));
    for (const auto& f : report.fits)
      if (f.model == report.bestNonMonotonic) {
        if (!f.window)
          throw std::invalid_argument(fmt::format(
              "the best non-monotonic fit, {}, has no unstable window (d sigma/d gdot < 0) in "
              "{}; fit.require_window = true needs one",
              f.model, describeInterval(report.windowSearchLow, report.windowSearchHigh)));
        if (f.window->draws > 0 && !(f.window->fractionWithWindow >= kMinWindowSupport))
          throw std::invalid_argument(fmt::format(
              "the unstable window {} of the best non-monotonic fit, {}, appears in only {:.0f} % "
              "of {} resampled parameter sets; fit.require_window = true needs at least {:.0f} %",
              describeInterval(f.window->best.low, f.window->best.high), f.model,
              100.0 * f.window->fractionWithWindow, f.window->draws, 100.0 * kMinWindowSupport));
      }
  }
  return report;
}

// ------------------------------------------------------------------------ input

std::vector<FlowPoint> parseFlowCurve(const Json& summary, const std::string& origin) {
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(fmt::format("flow curve '{}': {}", origin, what));
  };
  if (!summary.is_object() || !summary.contains("points")) fail("has no key 'points'");
  const Json& pts = summary["points"];
  if (!pts.is_array()) fail("'points' is not a list");
  std::vector<FlowPoint> out;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Json& p = pts[i];
    auto finite = [&](const Json& v, const std::string& key) {
      if (!v.is_number())
        fail(fmt::format("points[{}].{} = {} is not a finite number", i, key, v.dump()));
      const double x = v.get<double>();
      if (!std::isfinite(x))
        fail(fmt::format("points[{}].{} = {} is not a finite number", i, key, x));
      return x;
    };
    if (!p.is_object()) fail(fmt::format("points[{}] is not an object", i));
    if (!p.contains("rate")) fail(fmt::format("points[{}] has no key 'rate'", i));
    if (!p.contains("stress_xy") || !p["stress_xy"].is_object())
      fail(fmt::format("points[{}] has no object 'stress_xy'", i));
    const Json& s = p["stress_xy"];
    if (!s.contains("mean") || !s.contains("sem"))
      fail(fmt::format("points[{}].stress_xy needs 'mean' and 'sem'", i));
    FlowPoint fp;
    fp.rate = finite(p["rate"], "rate");
    fp.stress = finite(s["mean"], "stress_xy.mean");
    fp.sem = finite(s["sem"], "stress_xy.sem");
    if (!(fp.rate > 0.0))
      fail(fmt::format("points[{}].rate = {} is outside the allowed range (0, inf)", i, fp.rate));
    if (fp.stress < 0.0)
      fail(fmt::format("points[{}].stress_xy.mean = {} is negative: the stress resists the flow, "
                       "allowed [0, inf)", i, fp.stress));
    if (fp.sem < 0.0)
      fail(fmt::format("points[{}].stress_xy.sem = {} is outside the allowed range [0, inf)", i,
                       fp.sem));
    out.push_back(fp);
  }
  if (out.empty()) fail("'points' is empty; a flow curve needs rates to fit");
  return out;
}

std::vector<FlowPoint> readFlowCurve(const std::string& path) {
  namespace fs = std::filesystem;
  const std::string file =
      fs::is_directory(path) ? (fs::path(path) / "summary.json").string() : path;
  return parseFlowCurve(readJsonFile(file), file);
}

// ------------------------------------------------------------------------ output

namespace {
// Whether each end of the window lies inside the measured rates (otherwise it is extrapolated).
void markMeasuredRange(Json& window, const FitReport& report) {
  if (window.is_null()) return;
  double gMin = kInf;
  double gMax = 0.0;
  for (const auto& p : report.points) {
    gMin = std::min(gMin, p.rate);
    gMax = std::max(gMax, p.rate);
  }
  for (const char* end : {"low", "high"}) {
    const Json& v = window[end]["mean"];
    window[end]["in_measured_range"] =
        v.is_number() && v.get<double>() >= gMin && v.get<double>() <= gMax;
  }
}
}  // namespace

Json fitSummaryJson(const FitReport& report, const FitOptions& options, const Json& echoPoints) {
  Json out;
  Json opts;
  opts["models"] = options.models;
  opts["sem_floor"] = options.semFloorRelative;
  opts["scale_covariance"] = options.scaleCovariance;
  opts["require_window"] = options.requireWindow;
  opts["draws"] = options.draws;
  opts["seed"] = options.seed;
  opts["starts"] = options.starts;
  opts["window_extrapolation"] = options.windowExtrapolation;
  out["options"] = opts;
  out["window_search"] = {number(report.windowSearchLow), number(report.windowSearchHigh)};
  // Akaike weights from the selection score.
  double minScore = kInf;
  auto score = [&](const ModelFit& f) { return report.selection == "aicc" ? f.aicc : f.aic; };
  for (const auto& f : report.fits) minScore = std::min(minScore, score(f));
  double norm = 0.0;
  for (const auto& f : report.fits) norm += std::exp(-0.5 * (score(f) - minScore));

  Json models = Json::array();
  for (const auto& f : report.fits) {
    const auto& form = flowModel(f.model);
    const auto names = form.parameterNames();
    Json m;
    m["model"] = f.model;
    m["formula"] = form.formula();
    m["non_monotonic_form"] = form.nonMonotonicForm();
    Json params;
    Json sems;
    for (std::size_t j = 0; j < names.size(); ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      params[names[j]] = number(f.parameters(jj));
      sems[names[j]] = f.atBound[j] ? Json(nullptr) : number(std::sqrt(f.covariance(jj, jj)));
    }
    m["parameters"] = params;
    m["sem"] = sems;
    Json bound = Json::array();
    for (std::size_t j = 0; j < names.size(); ++j)
      if (f.atBound[j]) bound.push_back(names[j]);
    m["at_bound"] = bound;
    m["parameter_names"] = names;
    m["covariance"] = matrixJson(f.covariance);
    m["chi2"] = number(f.chi2);
    m["dof"] = f.dof;
    m["reduced_chi2"] = number(f.reducedChi2);
    m["aic"] = number(f.aic);
    m["aicc"] = number(f.aicc);
    m["bic"] = number(f.bic);
    m["akaike_weight"] = number(std::exp(-0.5 * (score(f) - minScore)) / norm);
    m["condition_number"] = number(f.conditionNumber);
    m["converged"] = f.converged;
    m["iterations"] = f.iterations;
    Json fitted = Json::array();
    Json residuals = Json::array();
    for (Eigen::Index i = 0; i < f.fitted.size(); ++i) {
      fitted.push_back(number(f.fitted(i)));
      residuals.push_back(number(f.residuals(i)));
    }
    m["fitted"] = fitted;
    m["residuals"] = residuals;
    m["unstable_window"] = windowJson(f.window);
    markMeasuredRange(m["unstable_window"], report);
    // A sampled curve so that plotting scripts need not re-implement the forms.
    Json rates = Json::array();
    Json stresses = Json::array();
    constexpr int kCurvePoints = 200;
    for (int i = 0; i < kCurvePoints; ++i) {
      const double g =
          report.windowSearchLow * std::pow(report.windowSearchHigh / report.windowSearchLow,
                                            static_cast<double>(i) / (kCurvePoints - 1));
      rates.push_back(g);
      stresses.push_back(number(form.stress(g, f.parameters)));
    }
    m["curve"] = {{"rate", rates}, {"stress", stresses}};
    models.push_back(m);
  }
  out["models"] = models;
  out["selection"] = report.selection;
  out["best"] = report.best;
  out["best_non_monotonic"] =
      report.bestNonMonotonic.empty() ? Json(nullptr) : Json(report.bestNonMonotonic);
  out["points"] = echoPoints;
  return out;
}

Json flowCurveJson(const FitReport& report, const ModelFit& fit) {
  const auto& form = flowModel(fit.model);
  const auto names = form.parameterNames();
  Json j;
  j["model"] = fit.model;
  j["formula"] = form.formula();
  Json params;
  for (std::size_t k = 0; k < names.size(); ++k)
    params[names[k]] = number(fit.parameters(static_cast<Eigen::Index>(k)));
  j["parameters"] = params;
  j["parameter_names"] = names;
  j["covariance"] = matrixJson(fit.covariance);
  double gMin = kInf;
  double gMax = 0.0;
  for (const auto& p : report.points) {
    gMin = std::min(gMin, p.rate);
    gMax = std::max(gMax, p.rate);
  }
  j["rate_range"] = {gMin, gMax};
  j["unstable_window"] = windowJson(fit.window);
  markMeasuredRange(j["unstable_window"], report);
  return j;
}

FitReport runFit(const std::string& flowCurveDir, const std::string& outDir,
                 const FitOptions& options) {
  namespace fs = std::filesystem;
  const fs::path input = fs::is_directory(flowCurveDir) ? fs::path(flowCurveDir) / "summary.json"
                                                        : fs::path(flowCurveDir);
  if (fs::exists(input) && fs::exists(fs::path(outDir) / "summary.json") &&
      fs::equivalent(input, fs::path(outDir) / "summary.json"))
    throw std::invalid_argument(fmt::format(
        "--out '{}' is the flow-curve directory; the fit would overwrite its summary.json",
        outDir));
  const Json summary = readJsonFile(input.string());
  const auto points = parseFlowCurve(summary, input.string());
  FitReport report;
  try {
    report = fitFlowCurve(points, options);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("flow curve '{}': {}", input.string(), e.what()));
  }
  Json out = fitSummaryJson(report, options, summary["points"]);
  out["flow_curve"] = input.string();
  const std::string chosen =
      report.bestNonMonotonic.empty() ? report.best : report.bestNonMonotonic;
  const ModelFit* fit = nullptr;
  for (const auto& f : report.fits)
    if (f.model == chosen) fit = &f;
  Json curve = flowCurveJson(report, *fit);
  curve["source"] = input.string();
  out["flow_curve_file"] = (fs::path(outDir) / "flow_curve.json").string();
  // Everything is computed; only now touch the output directory.
  writeJsonFile(outDir, curve, "flow_curve.json");
  writeJsonFile(outDir, out, "summary.json");
  return report;
}

// ------------------------------------------------------------------------ fitted curve

FittedCurve::FittedCurve(const std::string& model, Eigen::VectorXd parameters,
                         Eigen::MatrixXd covariance)
    : model_(model),
      form_(&flowModel(model)),
      parameters_(std::move(parameters)),
      covariance_(std::move(covariance)) {
  if (parameters_.size() != form_->parameterCount())
    throw std::invalid_argument(fmt::format("flow-curve model {} needs {} parameters, got {}",
                                            model_, form_->parameterCount(), parameters_.size()));
}

double FittedCurve::stress(double rate) const {
  if (rate < 0.0) return -form_->stress(-rate, parameters_);
  return form_->stress(rate, parameters_);
}

double FittedCurve::slope(double rate) const {
  return form_->slope(std::abs(rate), parameters_);
}

std::optional<UnstableWindow> FittedCurve::unstableWindow(double lo, double hi) const {
  return findUnstableWindow([this](double g) { return slope(g); }, lo, hi);
}

std::vector<FittedCurve> FittedCurve::resample(int draws, std::uint64_t seed) const {
  std::vector<FittedCurve> out;
  for (auto& t : resampleParameters(*form_, parameters_, covariance_, draws, seed)) {
    out.emplace_back(model_, t, covariance_);
    out.back().rateRange_ = rateRange_;
  }
  return out;
}

std::map<std::string, double> FittedCurve::parameterMap() const {
  std::map<std::string, double> m;
  const auto names = form_->parameterNames();
  for (std::size_t j = 0; j < names.size(); ++j)
    m[names[j]] = parameters_(static_cast<Eigen::Index>(j));
  return m;
}

std::unique_ptr<FittedCurve> loadFittedCurve(const std::string& path) {
  namespace fs = std::filesystem;
  const std::string file =
      fs::is_directory(path) ? (fs::path(path) / "flow_curve.json").string() : path;
  const Json j = readJsonFile(file);
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument(fmt::format("fitted flow curve '{}': {}", file, what));
  };
  if (!j.is_object() || !j.contains("model") || !j["model"].is_string())
    fail("has no string 'model'");
  const std::string model = j["model"].get<std::string>();
  const FlowModel* form = nullptr;
  try {
    form = &flowModel(model);
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  if (!j.contains("parameters") || !j["parameters"].is_object()) fail("has no object 'parameters'");
  const auto names = form->parameterNames();
  const auto k = static_cast<Eigen::Index>(names.size());
  VectorXd theta(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    const auto& name = names[static_cast<std::size_t>(i)];
    const Json& params = j["parameters"];
    if (!params.contains(name))
      fail(fmt::format("parameters.{} is missing (model {})", name, model));
    const Json& v = params[name];
    if (!v.is_number() || !std::isfinite(v.get<double>()))
      fail(fmt::format("parameters.{} = {} is not a finite number", name, v.dump()));
    theta(i) = v.get<double>();
  }
  const auto pos = form->positive();
  for (Eigen::Index i = 0; i < k; ++i)
    if (pos[static_cast<std::size_t>(i)] &&
        !(theta(i) > 0.0 && theta(i) <= form->upperBounds()[static_cast<std::size_t>(i)]))
      fail(fmt::format("parameters.{} = {} is outside the allowed range (0, {}]",
                       names[static_cast<std::size_t>(i)], theta(i),
                       form->upperBounds()[static_cast<std::size_t>(i)]));
  MatrixXd cov;
  if (j.contains("covariance") && j["covariance"].is_array()) {
    const Json& c = j["covariance"];
    if (static_cast<Eigen::Index>(c.size()) != k)
      fail(fmt::format("covariance is not {}x{}", k, k));
    cov.resize(k, k);
    for (Eigen::Index r = 0; r < k; ++r) {
      const Json& row = c[static_cast<std::size_t>(r)];
      if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != k)
        fail(fmt::format("covariance is not {}x{}", k, k));
      for (Eigen::Index s = 0; s < k; ++s) {
        const Json& v = row[static_cast<std::size_t>(s)];
        cov(r, s) = v.is_number() ? v.get<double>() : kNaN;  // null: not identifiable
      }
    }
  }
  auto curve = std::make_unique<FittedCurve>(model, theta, cov);
  if (j.contains("rate_range")) {
    const Json& r = j["rate_range"];
    if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number() ||
        !(r[0].get<double>() > 0.0 && r[1].get<double>() >= r[0].get<double>()))
      fail(fmt::format("rate_range = {} is not [low, high] with 0 < low <= high", r.dump()));
    curve->setRateRange(r[0].get<double>(), r[1].get<double>());
  }
  return curve;
}

}  // namespace rheoband::coupling
