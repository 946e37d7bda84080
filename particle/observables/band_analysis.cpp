#include "particle/observables/band_analysis.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "particle/least_squares.hpp"

namespace rheoband::particle {

namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
using Vector5 = Eigen::Matrix<double, 5, 1>;
using Matrix5 = Eigen::Matrix<double, 5, 5>;

double wrapSigned(double d, double length) {  // into [-L/2, L/2)
  return d - length * std::floor(d / length + 0.5);
}

// Value and gradient with respect to (gLow, gHigh, centre, halfWidth, width).
double model(double y, const Vector5& p, double length, Vector5* grad) {
  const double gl = p[0], gh = p[1], c = p[2], h = p[3], w = p[4];
  const double d = wrapSigned(y - c, length);
  const double a = 0.5 * (gh - gl);
  double bracket = 0.0, dc = 0.0, dh = 0.0, dw = 0.0;
  for (int m = -1; m <= 1; ++m) {
    const double up = (d + h + m * length) / w, down = (d - h + m * length) / w;
    const double tu = std::tanh(up), td = std::tanh(down);
    const double su = 1.0 - tu * tu, sd = 1.0 - td * td;
    bracket += tu - td;
    dc += (-su + sd) / w;
    dh += (su + sd) / w;
    dw += (-su * up + sd * down) / w;
  }
  if (grad != nullptr) *grad << 1.0 - 0.5 * bracket, 0.5 * bracket, a * dc, a * dh, a * dw;
  return gl + a * bracket;
}

}  // namespace

double tanhPair(double y, double gLow, double gHigh, double centre, double halfWidth,
                double width, double length) {
  Vector5 p;
  p << gLow, gHigh, centre, halfWidth, width;
  return model(y, p, length, nullptr);
}

TanhPairFit fitTanhPair(const std::vector<double>& y, const std::vector<double>& g,
                        const std::vector<double>& sem, double length,
                        const BandOptions& options) {
  const std::size_t n = y.size();
  if (g.size() != n || (!sem.empty() && sem.size() != n))
    throw std::invalid_argument("band fit: profile arrays differ in length (y " +
                                std::to_string(n) + ", rate " + std::to_string(g.size()) +
                                ", sem " + std::to_string(sem.size()) + ")");
  if (!(length > 0.0))
    throw std::invalid_argument("band fit: length = " + std::to_string(length) +
                                " is outside the allowed range (0, inf)");
  // Only finite points enter; a bin without particles has no rate.
  std::vector<double> yy, gg, ww;
  const bool weighted = !sem.empty() &&
                        std::all_of(sem.begin(), sem.end(), [](double s) { return s > 0.0 && std::isfinite(s); });
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(g[i]) || !std::isfinite(y[i])) continue;
    yy.push_back(y[i]);
    gg.push_back(g[i]);
    ww.push_back(weighted ? 1.0 / (sem[i] * sem[i]) : 1.0);
  }
  TanhPairFit fit;
  const std::size_t m = yy.size();
  if (m < 8) return fit;

  // Start: levels from the extremes, the band from the points above the mid level.
  std::vector<double> sorted = gg;
  std::sort(sorted.begin(), sorted.end());
  const double lo = sorted[m / 10], hi = sorted[m - 1 - m / 10];
  const double mid = 0.5 * (lo + hi);
  double cs = 0.0, sn = 0.0;
  std::size_t above = 0;
  for (std::size_t i = 0; i < m; ++i) {
    if (gg[i] <= mid) continue;
    ++above;
    const double angle = 2.0 * std::numbers::pi * yy[i] / length;
    cs += std::cos(angle);
    sn += std::sin(angle);
  }
  const double dy = length / static_cast<double>(m);
  Vector5 p;
  double c0 = std::atan2(sn, cs) * length / (2.0 * std::numbers::pi);
  if (c0 < 0.0) c0 += length;
  p << lo, hi, c0, std::clamp(0.5 * static_cast<double>(above) * dy, dy, 0.45 * length),
      std::max(dy, length / 50.0);

  auto cost = [&](const Vector5& q) {
    double s = 0.0;
    for (std::size_t i = 0; i < m; ++i) {
      const double r = gg[i] - model(yy[i], q, length, nullptr);
      s += ww[i] * r * r;
    }
    return s;
  };
  // The model's domain: the centre is periodic, 0 <= h <= L/2 and w >= 1e-3 bins; the solver's
  // trial points are evaluated at their projection onto it.
  auto project = [&](const Eigen::VectorXd& x) {
    Vector5 q = x;
    q[2] = q[2] - length * std::floor(q[2] / length);
    q[3] = std::clamp(q[3], 0.0, 0.5 * length);
    q[4] = std::max(q[4], 1e-3 * dy);
    return q;
  };
  std::vector<double> rootWeight(m);
  for (std::size_t i = 0; i < m; ++i) rootWeight[i] = std::sqrt(ww[i]);
  auto residuals = [&](const Eigen::VectorXd& x, Eigen::VectorXd& r) {
    const Vector5 q = project(x);
    for (std::size_t i = 0; i < m; ++i)
      r(static_cast<Eigen::Index>(i)) = rootWeight[i] * (gg[i] - model(yy[i], q, length, nullptr));
    return true;
  };
  auto jacobian = [&](const Eigen::VectorXd& x, Eigen::MatrixXd& j) {
    const Vector5 q = project(x);
    Vector5 grad;
    for (std::size_t i = 0; i < m; ++i) {
      model(yy[i], q, length, &grad);
      j.row(static_cast<Eigen::Index>(i)) = -rootWeight[i] * grad.transpose();
    }
  };
  LeastSquaresOptions solverOptions;
  solverOptions.costTolerance = 1e-12;
  solverOptions.stepTolerance = 1e-10;
  solverOptions.maxEvaluations = options.maxEvaluations;
  const LeastSquaresResult solution =
      leastSquares(residuals, jacobian, Eigen::VectorXd(p), static_cast<int>(m), solverOptions);
  p = project(solution.x);
  const double current = cost(p);
  fit.converged = solution.converged;
  // Covariance at the optimum.
  Matrix5 jtj = Matrix5::Zero();
  Vector5 grad;
  for (std::size_t i = 0; i < m; ++i) {
    model(yy[i], p, length, &grad);
    jtj += ww[i] * grad * grad.transpose();
  }
  fit.dof = static_cast<int>(m) - 5;
  fit.chi2 = current;
  const double reduced = fit.dof > 0 ? current / fit.dof : kNan;
  const double scale = weighted ? std::max(1.0, reduced) : reduced;
  // A degenerate fit leaves some parameter undetermined: its error is then unknown (NaN), never
  // a misleading zero. An interface narrower than a bin leaves w undetermined (the other four
  // errors then come from the fit with w held); a step sharper than a bin also leaves the edges
  // free inside their bins, so their error is the resolution, bin / sqrt(12), and only the two
  // levels are fitted quantities.
  const Eigen::FullPivLU<Matrix5> lu(jtj);
  Matrix5 cov = Matrix5::Constant(kNan);
  bool resolutionLimited = false;
  if (lu.isInvertible()) {
    cov = lu.inverse() * scale;
  } else {
    const Eigen::Matrix4d sub = jtj.topLeftCorner<4, 4>();
    const Eigen::FullPivLU<Eigen::Matrix4d> lu4(sub);
    if (lu4.isInvertible()) {
      cov.topLeftCorner<4, 4>() = lu4.inverse() * scale;
    } else {
      const Eigen::Matrix2d levels = jtj.topLeftCorner<2, 2>();
      const double det = levels.determinant();
      if (std::abs(det) > 1e-12 * std::abs(levels(0, 0) * levels(1, 1)))
        cov.topLeftCorner<2, 2>() = levels.inverse() * scale;
      resolutionLimited = true;
    }
  }
  // Orient so that the band at c is the fast one; a "band" of the slow phase is the complement.
  if (p[1] < p[0]) {
    std::swap(p[0], p[1]);
    p[2] = std::fmod(p[2] + 0.5 * length, length);
    p[3] = 0.5 * length - p[3];
  }
  fit.gLow = p[0];
  fit.gHigh = p[1];
  fit.centre = p[2];
  fit.halfWidth = p[3];
  fit.interfaceWidth = p[4];
  auto se = [&](int k) { return cov(k, k) >= 0.0 ? std::sqrt(cov(k, k)) : kNan; };
  fit.gLowSem = se(0);
  fit.gHighSem = se(1);
  fit.centreSem = se(2);
  fit.halfWidthSem = se(3);
  fit.interfaceWidthSem = se(4);
  if (resolutionLimited) fit.centreSem = fit.halfWidthSem = dy / std::sqrt(12.0);
  fit.fluidFraction = 2.0 * p[3] / length;
  fit.fluidFractionSem = 2.0 * fit.halfWidthSem / length;
  fit.solidFraction = 1.0 - fit.fluidFraction;
  fit.solidFractionSem = fit.fluidFractionSem;
  double meanG = 0.0;
  for (double v : gg) meanG += v;
  meanG /= static_cast<double>(m);
  const double contrast = fit.gHigh - fit.gLow;
  const double contrastVar = cov(0, 0) + cov(1, 1) - 2.0 * cov(0, 1);
  const double contrastSem = contrastVar >= 0.0 ? std::sqrt(contrastVar) : kNan;
  fit.banded = fit.converged && std::isfinite(contrastSem) &&
               contrast > options.minContrast * std::abs(meanG) && contrast > 3.0 * contrastSem &&
               fit.fluidFraction >= options.minFraction &&
               fit.fluidFraction <= 1.0 - options.minFraction && fit.interfaceWidth < 0.25 * length;
  return fit;
}

BandAnalysis::BandAnalysis(BandOptions options) : options_(options) {}

void BandAnalysis::addProfile(double time, const std::vector<double>& y,
                              const std::vector<double>& rate, const std::vector<double>& sem,
                              double length) {
  if (series_.time.empty()) {
    length_ = length;
    y_ = y;
  } else if (length != length_ || y.size() != y_.size()) {
    throw std::invalid_argument("band analysis: profile geometry changed (length " +
                                std::to_string(length) + ", bins " + std::to_string(y.size()) + ")");
  }
  const TanhPairFit fit = fitTanhPair(y, rate, sem, length, options_);
  double c = fit.centre;
  if (!series_.centre.empty()) {
    // Follow the band across the periodic boundary: take the image nearest the last position.
    const double last = series_.centre.back();
    c += length * std::round((last - c) / length);
  }
  series_.time.push_back(time);
  series_.centre.push_back(c);
  series_.centreSem.push_back(fit.centreSem);
  series_.fits.push_back(fit);
  rates_.push_back(rate);
}

void BandAnalysis::addWindows(const FlowProfilesResult& profiles, double length) {
  for (const auto& w : profiles.windows) addProfile(w.timeEnd, profiles.y, w.localRate, {}, length);
}

BandResult BandAnalysis::result() const {
  BandResult r = series_;
  if (r.time.empty()) return r;
  std::size_t banded = 0;
  for (const auto& f : r.fits) banded += f.banded ? 1 : 0;
  r.bandedFraction = static_cast<double>(banded) / static_cast<double>(r.fits.size());
  // Centralise: shift each profile by whole bins so its band centre lands on the middle bin.
  const std::size_t bins = y_.size();
  const double dy = length_ / static_cast<double>(bins);
  std::vector<double> sum(bins, 0.0), sum2(bins, 0.0), count(bins, 0.0);
  for (std::size_t p = 0; p < rates_.size(); ++p) {
    const auto centreBin = static_cast<long long>(std::floor(r.fits[p].centre / dy));
    const long long shift = static_cast<long long>(bins / 2) - centreBin;
    for (std::size_t b = 0; b < bins; ++b) {
      const double v = rates_[p][b];
      if (!std::isfinite(v)) continue;
      const long long nb = static_cast<long long>(bins);
      const auto to = static_cast<std::size_t>(((static_cast<long long>(b) + shift) % nb + nb) % nb);
      sum[to] += v;
      sum2[to] += v * v;
      count[to] += 1.0;
    }
  }
  r.centredY = y_;
  r.centredRate.assign(bins, kNan);
  r.centredRateSem.assign(bins, kNan);
  bool allSem = rates_.size() > 1;
  for (std::size_t b = 0; b < bins; ++b) {
    if (count[b] == 0.0) continue;
    const double m = sum[b] / count[b];
    r.centredRate[b] = m;
    if (count[b] > 1.0) {
      const double var = std::max(0.0, (sum2[b] - count[b] * m * m) / (count[b] - 1.0));
      r.centredRateSem[b] = std::sqrt(var / count[b]);
    }
    if (!(r.centredRateSem[b] > 0.0)) allSem = false;
  }
  r.centredFit = fitTanhPair(r.centredY, r.centredRate,
                             allSem ? r.centredRateSem : std::vector<double>{}, length_, options_);
  return r;
}

}  // namespace rheoband::particle
