// Constitutive fits (coupling/fit.hpp): recovery of known parameters, coverage of the confidence
// intervals against the binomial distribution, analytic derivatives against finite differences,
// the unstable window against analytic roots of sigma' = 0, and bad input.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "coupling/fit.hpp"

namespace rc = rheoband::coupling;
namespace fs = std::filesystem;
using Eigen::VectorXd;

namespace {

// The test's own normal generator (independent of the library's).
struct Gauss {
  explicit Gauss(std::uint64_t seed) : engine(seed) {}
  double operator()() {
    const double u1 = (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53;
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  std::mt19937_64 engine;
};

std::vector<double> logRates(double lo, double hi, int count) {
  std::vector<double> g;
  for (int i = 0; i < count; ++i) g.push_back(lo * std::pow(hi / lo, double(i) / (count - 1)));
  return g;
}

// Points of a known curve with standard errors relSem*|sigma| and, when `noise`, Gaussian noise
// of exactly that size.
std::vector<rc::FlowPoint> synthetic(const rc::FlowModel& model, const VectorXd& theta,
                                     const std::vector<double>& rates, double relSem,
                                     Gauss* noise) {
  std::vector<rc::FlowPoint> pts;
  for (double g : rates) {
    const double s = model.stress(g, theta);
    const double sem = relSem * std::abs(s);
    pts.push_back({g, s + (noise ? sem * (*noise)() : 0.0), sem});
  }
  return pts;
}

struct Case {
  std::string model;
  std::vector<double> theta;
};

// Parameters in the range of MD flow curves (stresses 1e-4..1e-2, rates 1e-4..1e-1); the
// attractive forms have their stress maximum below and their minimum inside the measured range.
std::vector<Case> cases() {
  return {
      {"herschel_bulkley", {2e-3, 5e-2, 0.5}},
      {"bagnold", {2.0}},
      {"bagnold_viscous", {2.0, 5e-2}},
      {"attractive_bagnold", {3e-3, 1e3, 3.0, 5e-2, 1.0}},
      {"attractive_power", {3e-3, 1e3, 2.0, 0.1, 1.5}},
  };
}

VectorXd vec(const std::vector<double>& v) {
  return Eigen::Map<const VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// chi2 of a parameter set with the weights the fit uses.
double chi2At(const rc::FlowModel& m, const std::vector<rc::FlowPoint>& pts, const VectorXd& t) {
  const VectorXd s = rc::flooredSem(pts, rc::FitOptions{}.semFloorRelative);
  double chi2 = 0.0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double r = (pts[i].stress - m.stress(pts[i].rate, t)) / s(static_cast<Eigen::Index>(i));
    chi2 += r * r;
  }
  return chi2;
}

rc::FitOptions noWindowOptions() {
  rc::FitOptions o;
  o.draws = 0;
  return o;
}

// P(X <= k) for X ~ Binomial(n, p), summed in log space.
double binomialCdf(int k, int n, double p) {
  double sum = 0.0;
  for (int i = 0; i <= k; ++i)
    sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) +
                    i * std::log(p) + (n - i) * std::log1p(-p));
  return sum;
}

// The acceptance interval [lo, hi] of the count of successes: each tail has probability <= a/2.
std::pair<int, int> binomialAcceptance(int n, double p, double a) {
  int lo = 0;
  while (binomialCdf(lo, n, p) <= a / 2.0) ++lo;  // P(X < lo) <= a/2
  int hi = n;
  while (hi > 0 && 1.0 - binomialCdf(hi - 1, n, p) <= a / 2.0) --hi;  // P(X > hi) <= a/2
  return {lo, hi};
}

// Roots in (0, inf) of the polynomial sum c_i x^i from the eigenvalues of its companion matrix.
std::vector<double> positiveRealRoots(const std::vector<double>& c) {
  const int deg = static_cast<int>(c.size()) - 1;
  Eigen::MatrixXd comp = Eigen::MatrixXd::Zero(deg, deg);
  for (int i = 1; i < deg; ++i) comp(i, i - 1) = 1.0;
  for (int i = 0; i < deg; ++i) comp(i, deg - 1) = -c[static_cast<std::size_t>(i)] / c.back();
  Eigen::EigenSolver<Eigen::MatrixXd> es(comp);
  std::vector<double> roots;
  for (int i = 0; i < deg; ++i) {
    const auto z = es.eigenvalues()(i);
    if (std::abs(z.imag()) < 1e-9 * std::abs(z) && z.real() > 0.0) roots.push_back(z.real());
  }
  std::sort(roots.begin(), roots.end());
  return roots;
}

// sigma' = 0 of the attractive_bagnold form with an integer m, in x = g tau, multiplied by
// (1 + x^m)^2: (eta + 2 B x / tau)(1 + 2 x^m + x^2m) - sigma_a m tau x^(m-1) = 0, a polynomial
// of degree 2m + 1.
std::vector<double> attractiveBagnoldRoots(const std::vector<double>& t) {
  const double sa = t[0], tau = t[1], eta = t[3], b = t[4];
  const int m = static_cast<int>(t[2]);
  const double c0 = eta, c1 = 2.0 * b / tau;
  std::vector<double> c(static_cast<std::size_t>(2 * m + 2), 0.0);
  for (int p : {0, m, 2 * m}) {
    const double w = p == m ? 2.0 : 1.0;
    c[static_cast<std::size_t>(p)] += w * c0;
    c[static_cast<std::size_t>(p + 1)] += w * c1;
  }
  c[static_cast<std::size_t>(m - 1)] -= sa * m * tau;
  auto x = positiveRealRoots(c);
  for (auto& v : x) v /= tau;
  return x;
}

std::string tempDir(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("rheoband_test_fit_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}
std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

rc::Json flowCurveSummary(const std::vector<rc::FlowPoint>& pts) {
  rc::Json points = rc::Json::array();
  for (const auto& p : pts) {
    rc::Json j;
    j["rate"] = p.rate;
    j["stress_xy"] = rc::meanSem(p.stress, p.sem);
    j["pressure"] = rc::meanSem(1.0, 0.01);
    points.push_back(j);
  }
  return {{"points", points}};
}

// The what() of the std::invalid_argument thrown by f; fails the test when none is thrown.
template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no std::invalid_argument thrown";
  return "";
}

}  // namespace

TEST(FitModels, SlopeMatchesFiniteDifferences) {
  for (const auto& c : cases()) {
    const auto& m = rc::flowModel(c.model);
    const VectorXd t = vec(c.theta);
    for (double g : logRates(1e-5, 1.0, 11)) {
      const double h = 1e-5 * g;
      const double fd = (m.stress(g + h, t) - m.stress(g - h, t)) / (2.0 * h);
      // Truncation ~ h^2 sigma''' ~ 1e-10 |sigma|/g; round-off ~ 1e-16 |sigma| / h.
      const double scale = std::abs(m.stress(g, t)) / g;
      EXPECT_NEAR(m.slope(g, t), fd, 1e-7 * scale) << c.model << " at g = " << g;
    }
  }
}

TEST(FitModels, ParameterGradientMatchesFiniteDifferences) {
  for (const auto& c : cases()) {
    const auto& m = rc::flowModel(c.model);
    const VectorXd t = vec(c.theta);
    for (double g : logRates(1e-5, 1.0, 7)) {
      const VectorXd grad = m.gradient(g, t);
      for (Eigen::Index j = 0; j < t.size(); ++j) {
        const double h = 1e-6 * std::abs(t(j));
        VectorXd tp = t, tm = t;
        tp(j) += h;
        tm(j) -= h;
        const double fd = (m.stress(g, tp) - m.stress(g, tm)) / (2.0 * h);
        EXPECT_NEAR(grad(j), fd, 1e-6 * std::abs(m.stress(g, t)) / std::abs(t(j)))
            << c.model << " d/d" << m.parameterNames()[static_cast<std::size_t>(j)];
      }
    }
  }
}

TEST(Fit, NoiseFreeDataGiveTheExactParameters) {
  const auto rates = logRates(1e-4, 1e-1, 13);
  for (const auto& c : cases()) {
    const auto& m = rc::flowModel(c.model);
    const auto pts = synthetic(m, vec(c.theta), rates, 0.02, nullptr);
    const auto fit = rc::fitModel(m, pts, noWindowOptions(), false);
    EXPECT_TRUE(fit.converged) << c.model;
    EXPECT_LT(fit.chi2, 1e-12) << c.model;
    for (std::size_t j = 0; j < c.theta.size(); ++j)
      EXPECT_NEAR(fit.parameters(static_cast<Eigen::Index>(j)), c.theta[j],
                  1e-6 * std::abs(c.theta[j]))
          << c.model << " " << m.parameterNames()[j];
  }
}

TEST(Fit, RecoversParametersFromNoisyData) {
  const auto rates = logRates(1e-4, 1e-1, 13);
  Gauss noise(7);
  for (const auto& c : cases()) {
    const auto& m = rc::flowModel(c.model);
    const auto pts = synthetic(m, vec(c.theta), rates, 0.02, &noise);
    const auto fit = rc::fitModel(m, pts, noWindowOptions(), false);
    EXPECT_EQ(fit.dof, 13 - m.parameterCount());
    // The multi-start found at least the optimum the true parameters lie near.
    EXPECT_LE(fit.chi2, chi2At(m, pts, vec(c.theta)) * (1.0 + 1e-12)) << c.model;
    EXPECT_NEAR(fit.reducedChi2, fit.chi2 / fit.dof, 1e-15 * fit.chi2);
    EXPECT_NEAR(fit.aic, fit.chi2 + 2.0 * m.parameterCount(), 1e-12);
    for (std::size_t j = 0; j < c.theta.size(); ++j) {
      const auto jj = static_cast<Eigen::Index>(j);
      const double pull = (fit.parameters(jj) - c.theta[j]) / std::sqrt(fit.covariance(jj, jj));
      // 4 sigma: a Gaussian pull exceeds it with probability 6e-5.
      EXPECT_LT(std::abs(pull), 4.0) << c.model << " " << m.parameterNames()[j];
    }
    // Residuals are (data - model) / sem and their squares sum to chi2.
    EXPECT_NEAR(fit.residuals.squaredNorm(), fit.chi2, 1e-9 * fit.chi2);
    const double sem0 = rc::flooredSem(pts, rc::FitOptions{}.semFloorRelative)(0);
    EXPECT_NEAR(fit.residuals(0), (pts[0].stress - fit.fitted(0)) / sem0,
                1e-9 * (1.0 + std::abs(fit.residuals(0))));
  }
}

// Over 400 noisy realisations the intervals theta +- z sqrt(C_jj) must contain the true value
// with the nominal frequency; the count is checked against the binomial acceptance interval
// of the nominal probability, with the total false-alarm probability 1 % split (Bonferroni) over
// all the checks of this test.
TEST(Fit, ConfidenceIntervalsHaveNominalCoverage) {
  constexpr int kDraws = 400;
  const auto rates = logRates(1e-4, 1e-1, 13);
  const double levels[2][2] = {{1.0, 0.6826894921370859}, {1.959963984540054, 0.95}};
  int checks = 0;
  for (const auto& c : cases()) checks += 2 * static_cast<int>(c.theta.size());
  const double alpha = 0.01 / checks;
  Gauss noise(2026);
  for (const auto& c : cases()) {
    const auto& m = rc::flowModel(c.model);
    const auto k = c.theta.size();
    std::vector<std::array<int, 2>> inside(k, {0, 0});
    int worseThanTruth = 0;  // fits that missed the global optimum
    for (int d = 0; d < kDraws; ++d) {
      const auto pts = synthetic(m, vec(c.theta), rates, 0.02, &noise);
      const auto fit = rc::fitModel(m, pts, noWindowOptions(), false);
      if (fit.chi2 > chi2At(m, pts, vec(c.theta)) * (1.0 + 1e-12)) ++worseThanTruth;
      for (std::size_t j = 0; j < k; ++j) {
        const auto jj = static_cast<Eigen::Index>(j);
        const double pull =
            std::abs(fit.parameters(jj) - c.theta[j]) / std::sqrt(fit.covariance(jj, jj));
        for (int l = 0; l < 2; ++l)
          if (pull <= levels[l][0]) ++inside[j][static_cast<std::size_t>(l)];
      }
    }
    EXPECT_EQ(worseThanTruth, 0) << c.model;
    for (std::size_t j = 0; j < k; ++j) {
      for (int l = 0; l < 2; ++l) {
        const auto [lo, hi] = binomialAcceptance(kDraws, levels[l][1], alpha);
        const int n = inside[j][static_cast<std::size_t>(l)];
        EXPECT_GE(n, lo) << c.model << " " << m.parameterNames()[j] << " level " << levels[l][1];
        EXPECT_LE(n, hi) << c.model << " " << m.parameterNames()[j] << " level " << levels[l][1];
      }
    }
  }
}

TEST(Fit, PointOrderDoesNotMatterAndSemsAreFloored) {
  const auto c = cases()[4];
  const auto& m = rc::flowModel(c.model);
  Gauss noise(21);
  auto pts = synthetic(m, vec(c.theta), logRates(1e-4, 1e-1, 13), 0.02, &noise);
  const auto a = rc::fitModel(m, pts, noWindowOptions(), false);
  std::reverse(pts.begin(), pts.end());
  std::swap(pts[2], pts[7]);
  const auto b = rc::fitModel(m, pts, noWindowOptions(), false);
  EXPECT_NEAR(b.chi2, a.chi2, 1e-9 * a.chi2);
  for (Eigen::Index j = 0; j < a.parameters.size(); ++j)
    EXPECT_NEAR(b.parameters(j), a.parameters(j), 1e-6 * std::sqrt(a.covariance(j, j)));
  // s_i = max(sem_i, f max(|sigma_i|, 1e-9 max|sigma|)).
  std::vector<rc::FlowPoint> q = {
      {1e-3, 2.0, 0.0}, {2e-3, -4.0, 1e-2}, {3e-3, 0.0, 0.0}, {4e-3, 1.0, 5e-3}};
  const VectorXd s = rc::flooredSem(q, 1e-3);
  EXPECT_EQ(s(0), 2e-3);
  EXPECT_EQ(s(1), 1e-2);
  EXPECT_EQ(s(2), 1e-3 * 4e-9);
  EXPECT_EQ(s(3), 5e-3);
}

TEST(Fit, ScaledCovarianceIsReducedChi2TimesUnscaled) {
  const auto& m = rc::flowModel("herschel_bulkley");
  Gauss noise(3);
  const auto pts = synthetic(m, vec(cases()[0].theta), logRates(1e-4, 1e-1, 13), 0.02, &noise);
  auto o = noWindowOptions();
  const auto plain = rc::fitModel(m, pts, o, false);
  o.scaleCovariance = true;
  const auto scaled = rc::fitModel(m, pts, o, false);
  EXPECT_LT((scaled.covariance - plain.reducedChi2 * plain.covariance).norm(),
            1e-10 * scaled.covariance.norm());
}

TEST(Window, CubicSlopeRootsAreExact) {
  // sigma = a[(g - gm)^3/3 - delta^2 (g - gm)]: sigma' = a[(g - gm)^2 - delta^2] < 0 on
  // (gm - delta, gm + delta).
  const double a = 3.0, gm = 2e-3, delta = 1.2e-3;
  const auto w = rc::findUnstableWindow(
      [&](double g) { return a * ((g - gm) * (g - gm) - delta * delta); }, 1e-4, 1e-1);
  ASSERT_TRUE(w.has_value());
  EXPECT_NEAR(w->low, gm - delta, 1e-12 * gm);
  EXPECT_NEAR(w->high, gm + delta, 1e-12 * gm);
  EXPECT_FALSE(w->lowOpen);
  EXPECT_FALSE(w->highOpen);
  EXPECT_FALSE(rc::findUnstableWindow([](double g) { return g; }, 1e-4, 1e-1).has_value());
  // Only windows that overlap the measured rates count; among those the widest is reported.
  const auto twoWindows = [](double g) {
    return (g - 2e-4) * (g - 3e-4) * (g - 1e-2) * (g - 5e-2);
  };
  const auto wide = rc::findUnstableWindow(twoWindows, 1e-5, 1.0);
  ASSERT_TRUE(wide.has_value());
  EXPECT_NEAR(wide->low, 1e-2, 1e-14);
  EXPECT_NEAR(wide->high, 5e-2, 1e-14);
  const auto measured = rc::findUnstableWindow(twoWindows, 1e-5, 1.0, 400, 1e-4, 1e-3);
  ASSERT_TRUE(measured.has_value());
  EXPECT_NEAR(measured->low, 2e-4, 1e-16);
  EXPECT_NEAR(measured->high, 3e-4, 1e-16);
  EXPECT_FALSE(rc::findUnstableWindow(twoWindows, 1e-5, 1.0, 400, 1e-3, 5e-3).has_value());
}

TEST(Window, AttractiveBagnoldWindowIsTheRootPairOfItsPolynomial) {
  const std::vector<double> t = cases()[3].theta;
  const auto roots = attractiveBagnoldRoots(t);
  ASSERT_EQ(roots.size(), 2u);
  const rc::FittedCurve curve("attractive_bagnold", vec(t));
  const auto w = curve.unstableWindow(1e-5, 1.0);
  ASSERT_TRUE(w.has_value());
  EXPECT_NEAR(w->low, roots[0], 1e-10 * roots[0]);
  EXPECT_NEAR(w->high, roots[1], 1e-10 * roots[1]);
  // The odd extension: stress(-g) = -stress(g), slope(-g) = slope(g).
  EXPECT_EQ(curve.stress(-1e-3), -curve.stress(1e-3));
  EXPECT_EQ(curve.slope(-1e-3), curve.slope(1e-3));
}

TEST(Window, AttractivePowerWindowIsOpenBelowAndEndsAtTheClosedFormRoot) {
  // m = n = 2: sigma' = 2x[-sigma_a tau/(1+x^2)^2 + k/tau] vanishes (x > 0) only at
  // x^2 = sqrt(sigma_a tau^2 / k) - 1 and is negative below it.
  const double sa = 3e-3, tau = 1e3, k = 0.1;
  const rc::FittedCurve curve("attractive_power", vec({sa, tau, 2.0, k, 2.0}));
  const double g2 = std::sqrt(std::sqrt(sa * tau * tau / k) - 1.0) / tau;
  const auto w = curve.unstableWindow(1e-6, 1.0);
  ASSERT_TRUE(w.has_value());
  EXPECT_TRUE(w->lowOpen);
  EXPECT_EQ(w->low, 1e-6);
  EXPECT_FALSE(w->highOpen);
  EXPECT_NEAR(w->high, g2, 1e-10 * g2);
}

TEST(Window, FitReportsTheWindowOfTheTrueCurveWithResampledErrors) {
  const auto c = cases()[3];
  const auto& m = rc::flowModel(c.model);
  const auto roots = attractiveBagnoldRoots(c.theta);
  ASSERT_EQ(roots.size(), 2u);
  rc::FitOptions o;
  o.draws = 1000;
  // Noise-free: the best-fit window is the true one.
  {
    const auto pts = synthetic(m, vec(c.theta), logRates(1e-4, 1e-1, 13), 0.02, nullptr);
    const auto fit = rc::fitModel(m, pts, o);
    ASSERT_TRUE(fit.window.has_value());
    EXPECT_NEAR(fit.window->best.low, roots[0], 1e-6 * roots[0]);
    EXPECT_NEAR(fit.window->best.high, roots[1], 1e-6 * roots[1]);
  }
  // With small errors the resampled spread of each end equals the delta-method propagation
  // var(g*) = grad^T C grad, grad = -(d sigma'/d theta) / sigma'' at the root; the tolerance is
  // 5 standard errors of a standard deviation estimated from n draws, 1/sqrt(2(n-1)).
  Gauss noise(11);
  const auto pts = synthetic(m, vec(c.theta), logRates(1e-4, 1e-1, 13), 0.002, &noise);
  const auto fit = rc::fitModel(m, pts, o);
  ASSERT_TRUE(fit.window.has_value());
  EXPECT_EQ(fit.window->fractionWithWindow, 1.0);
  const VectorXd t = fit.parameters;
  for (int end = 0; end < 2; ++end) {
    const double g = end == 0 ? fit.window->best.low : fit.window->best.high;
    const double hg = 1e-5 * g;
    const double curvature = (m.slope(g + hg, t) - m.slope(g - hg, t)) / (2.0 * hg);
    VectorXd grad(t.size());
    for (Eigen::Index j = 0; j < t.size(); ++j) {
      const double h = 1e-6 * std::abs(t(j));
      VectorXd tp = t, tm = t;
      tp(j) += h;
      tm(j) -= h;
      grad(j) = -(m.slope(g, tp) - m.slope(g, tm)) / (2.0 * h) / curvature;
    }
    const double sd = std::sqrt(grad.dot(fit.covariance * grad));
    const double sem = end == 0 ? fit.window->lowSem : fit.window->highSem;
    EXPECT_NEAR(sem, sd, 5.0 / std::sqrt(2.0 * (o.draws - 1)) * sd) << "end " << end;
  }
}

TEST(Fit, RunFitWritesSummaryAndALoadableCurve) {
  const auto c = cases()[3];
  const auto& m = rc::flowModel(c.model);
  Gauss noise(5);
  const auto pts = synthetic(m, vec(c.theta), logRates(1e-4, 1e-1, 13), 0.02, &noise);
  const auto in = tempDir("run_in");
  const auto out = tempDir("run_out");
  rc::writeJsonFile(in, flowCurveSummary(pts));
  rc::FitOptions o;
  o.draws = 200;
  o.requireWindow = true;
  const auto report = rc::runFit(in, out, o);
  const auto summary = rc::readJsonFile(out + "/summary.json");
  ASSERT_EQ(summary["models"].size(), rc::flowModelNames().size());
  EXPECT_EQ(summary["points"], flowCurveSummary(pts)["points"]);
  EXPECT_EQ(summary["best"], report.best);
  for (const auto& model : summary["models"]) {
    EXPECT_EQ(model["dof"].get<int>(), 13 - static_cast<int>(model["parameter_names"].size()));
    EXPECT_EQ(model["covariance"].size(), model["parameter_names"].size());
  }
  // The best non-monotonic model, read back, is the same curve.
  const auto curve = rc::loadFittedCurve(out);
  ASSERT_EQ(curve->model(), report.bestNonMonotonic);
  const rc::ModelFit* fit = nullptr;
  for (const auto& f : report.fits)
    if (f.model == report.bestNonMonotonic) fit = &f;
  ASSERT_NE(fit, nullptr);
  const auto& form = rc::flowModel(fit->model);
  for (double g : logRates(1e-4, 1e-1, 5)) {
    EXPECT_EQ(curve->stress(g), form.stress(g, fit->parameters));
    EXPECT_EQ(curve->slope(g), form.slope(g, fit->parameters));
  }
  EXPECT_EQ((curve->covariance() - fit->covariance).norm(), 0.0);
  EXPECT_EQ(curve->rateRange().first, pts.front().rate);
  EXPECT_EQ(curve->rateRange().second, pts.back().rate);
  EXPECT_EQ(curve->parameterMap().at("tau_a"), fit->parameters(1));
  // Resampled curves are reproducible from the seed.
  const auto a = curve->resample(3, 42);
  const auto b = curve->resample(3, 42);
  ASSERT_EQ(a.size(), 3u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].parameters(), b[i].parameters());
  EXPECT_NE(a[0].parameters(), a[1].parameters());
}

// ------------------------------------------------------------------ bad input

TEST(FitBadInput, MissingAndCorruptFiles) {
  const auto dir = tempDir("bad_files");
  std::string e = errorOf([&] { rc::readFlowCurve(dir + "/nothing"); });
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
  writeText(dir + "/summary.json", "{\"points\": [ {\"rate\": 1e-3, ");
  e = errorOf([&] { rc::readFlowCurve(dir); });
  EXPECT_NE(e.find("not valid JSON"), std::string::npos) << e;
  writeText(dir + "/summary.json", "{\"rates\": []}");
  e = errorOf([&] { rc::readFlowCurve(dir); });
  EXPECT_NE(e.find("'points'"), std::string::npos) << e;
  e = errorOf([&] { rc::loadFittedCurve(dir + "/none.json"); });
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
  writeText(dir + "/curve.json", R"({"model": "cubic_spline", "parameters": {}})");
  e = errorOf([&] { rc::loadFittedCurve(dir + "/curve.json"); });
  EXPECT_NE(e.find("cubic_spline"), std::string::npos) << e;
  writeText(dir + "/curve.json", R"({"model": "bagnold_viscous", "parameters": {"B": 1}})");
  e = errorOf([&] { rc::loadFittedCurve(dir + "/curve.json"); });
  EXPECT_NE(e.find("parameters.eta is missing"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(FitBadInput, NonFiniteAndOutOfRangeValues) {
  const auto pts =
      synthetic(rc::flowModel("bagnold"), vec({2.0}), logRates(1e-3, 1e-1, 4), 0.02, nullptr);
  auto j = flowCurveSummary(pts);
  j["points"][2]["stress_xy"]["mean"] = nullptr;  // how meanSem writes a NaN
  std::string e = errorOf([&] { rc::parseFlowCurve(j, "fc.json"); });
  EXPECT_NE(e.find("points[2].stress_xy.mean = null is not a finite number"), std::string::npos)
      << e;
  j = flowCurveSummary(pts);
  j["points"][1]["rate"] = -1e-3;
  e = errorOf([&] { rc::parseFlowCurve(j, "fc.json"); });
  EXPECT_NE(e.find("points[1].rate = -0.001 is outside the allowed range (0, inf)"),
            std::string::npos)
      << e;
  j = flowCurveSummary(pts);
  j["points"][0]["stress_xy"]["sem"] = -1.0;
  e = errorOf([&] { rc::parseFlowCurve(j, "fc.json"); });
  EXPECT_NE(e.find("outside the allowed range [0, inf)"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(FitBadInput, TooFewRatesForAModel) {
  const auto& m = rc::flowModel("attractive_bagnold");
  const auto pts = synthetic(m, vec(cases()[3].theta), logRates(1e-4, 1e-1, 5), 0.02, nullptr);
  const std::string e = errorOf([&] { rc::fitFlowCurve(pts, rc::FitOptions{}); });
  EXPECT_NE(e.find("5 distinct rates are too few: model attractive_bagnold has 5 parameters and "
                   "needs at least 6"),
            std::string::npos)
      << e;
  // Replicates at the same rates do not count as rates.
  auto doubled = pts;
  for (const auto& p : pts) doubled.push_back({p.rate, p.stress * 1.01, p.sem});
  const std::string e2 = errorOf([&] { rc::fitFlowCurve(doubled, rc::FitOptions{}); });
  EXPECT_NE(e2.find("5 distinct rates are too few"), std::string::npos) << e2;
  // The same points are enough for the three-parameter form alone.
  rc::FitOptions o;
  o.models = {"herschel_bulkley"};
  o.draws = 0;
  EXPECT_NO_THROW(rc::fitFlowCurve(pts, o));
}

TEST(FitBadInput, NoUnstableWindowWhenOneIsRequiredAndNothingIsOverwritten) {
  // A monotonic (Herschel-Bulkley) flow curve: the non-monotonic forms fit it without a window.
  const auto& hb = rc::flowModel("herschel_bulkley");
  Gauss noise(9);
  const auto pts = synthetic(hb, vec(cases()[0].theta), logRates(1e-4, 1e-1, 13), 0.02, &noise);
  const auto in = tempDir("nowin_in");
  const auto out = tempDir("nowin_out");
  rc::writeJsonFile(in, flowCurveSummary(pts));
  writeText(out + "/summary.json", "earlier summary\n");
  writeText(out + "/flow_curve.json", "earlier curve\n");
  rc::FitOptions o;
  o.draws = 50;
  o.requireWindow = true;
  const std::string e = errorOf([&] { rc::runFit(in, out, o); });
  EXPECT_NE(e.find("has no unstable window"), std::string::npos) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
  EXPECT_EQ(readText(out + "/summary.json"), "earlier summary\n");
  EXPECT_EQ(readText(out + "/flow_curve.json"), "earlier curve\n");
  // Writing the fit over the flow curve itself is refused.
  o.requireWindow = false;
  const auto before = readText(in + "/summary.json");
  const std::string e2 = errorOf([&] { rc::runFit(in, in, o); });
  EXPECT_NE(e2.find("would overwrite"), std::string::npos) << e2;
  EXPECT_EQ(readText(in + "/summary.json"), before);
  // Without the requirement the same data fit.
  EXPECT_NO_THROW(rc::runFit(in, out, o));
  EXPECT_NE(readText(out + "/summary.json"), "earlier summary\n");
}

TEST(FitBadInput, SceneOptions) {
  auto scene = rc::Scene::fromString("[fit]\nmodels = \"herschel_bulkley, bagnold\"\n");
  const auto o = rc::fitOptionsFromScene(scene);
  EXPECT_EQ(o.models, (std::vector<std::string>{"herschel_bulkley", "bagnold"}));
  scene.set("fit.models=herschel_bulkley,cross");
  std::string e = errorOf([&] { rc::fitOptionsFromScene(scene); });
  EXPECT_NE(e.find("unknown model 'cross'"), std::string::npos) << e;
  auto scene2 = rc::Scene::fromString("[fit]\nsem_floor = -0.1\n");
  e = errorOf([&] { rc::fitOptionsFromScene(scene2); });
  EXPECT_NE(e.find("fit.sem_floor"), std::string::npos) << e;
  auto scene3 = rc::Scene::fromString("[fit]\nmodles = \"bagnold\"\n");
  e = errorOf([&] { rc::fitOptionsFromScene(scene3); });
  EXPECT_NE(e.find("scene key fit.modles is unknown"), std::string::npos) << e;
}

// A drop sharper than the bound of m: the fit runs m to the bound, where it is held fixed; the
// covariance of the other parameters is then the inverse of J^T W J over those alone (computed
// here from a finite-difference Jacobian), and resampling never moves m.
TEST(Fit, ParameterAtItsBoundIsHeldFixed) {
  const auto& m = rc::flowModel("attractive_power");
  const VectorXd truth = vec({3e-3, 1e3, 40.0, 0.1, 1.5});
  const auto pts = synthetic(m, truth, logRates(1e-4, 1e-1, 13), 0.02, nullptr);
  rc::FitOptions o;
  o.draws = 100;
  const auto fit = rc::fitModel(m, pts, o);
  ASSERT_EQ(fit.atBound.size(), 5u);
  EXPECT_TRUE(fit.atBound[2]);
  EXPECT_NEAR(fit.parameters(2), rc::kMaxAttractiveExponent, 1e-6);
  EXPECT_EQ(fit.covariance.row(2).norm(), 0.0);
  EXPECT_EQ(fit.covariance.col(2).norm(), 0.0);
  std::vector<Eigen::Index> freeCols;
  for (Eigen::Index c = 0; c < 5; ++c)
    if (!fit.atBound[static_cast<std::size_t>(c)]) freeCols.push_back(c);
  ASSERT_FALSE(freeCols.empty());
  const VectorXd s = rc::flooredSem(pts, o.semFloorRelative);
  Eigen::MatrixXd j(static_cast<Eigen::Index>(pts.size()),
                    static_cast<Eigen::Index>(freeCols.size()));
  for (std::size_t c = 0; c < freeCols.size(); ++c) {
    const auto p = freeCols[c];
    const double h = 1e-6 * std::abs(fit.parameters(p));
    VectorXd tp = fit.parameters, tm = fit.parameters;
    tp(p) += h;
    tm(p) -= h;
    for (std::size_t i = 0; i < pts.size(); ++i)
      j(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) =
          (m.stress(pts[i].rate, tp) - m.stress(pts[i].rate, tm)) / (2.0 * h) /
          s(static_cast<Eigen::Index>(i));
  }
  const Eigen::MatrixXd expected = (j.transpose() * j).inverse();
  for (std::size_t a = 0; a < freeCols.size(); ++a)
    for (std::size_t b = 0; b < freeCols.size(); ++b) {
      const double e = expected(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
      EXPECT_NEAR(
          fit.covariance(freeCols[a], freeCols[b]), e,
          1e-5 * std::sqrt(expected(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(a)) *
                           expected(static_cast<Eigen::Index>(b), static_cast<Eigen::Index>(b))));
    }
  const rc::FittedCurve curve(fit.model, fit.parameters, fit.covariance);
  for (const auto& draw : curve.resample(20, 3)) EXPECT_EQ(draw.parameters()(2), fit.parameters(2));
}

// The resampled error of each window end has nominal coverage of the true end: over 200 noisy
// realisations |end - true end| <= sem must hold with the frequency P(|Z| <= 1), checked
// against the binomial acceptance interval at false-alarm probability 1e-3 per end.
TEST(Window, ResampledErrorsCoverTheTrueWindow) {
  constexpr int kRealisations = 200;
  const auto c = cases()[3];
  const auto& m = rc::flowModel(c.model);
  const auto roots = attractiveBagnoldRoots(c.theta);
  ASSERT_EQ(roots.size(), 2u);
  rc::FitOptions o;
  o.draws = 200;
  Gauss noise(77);
  int inside[2] = {0, 0};
  for (int r = 0; r < kRealisations; ++r) {
    const auto pts = synthetic(m, vec(c.theta), logRates(1e-4, 1e-1, 13), 0.02, &noise);
    const auto fit = rc::fitModel(m, pts, o);
    ASSERT_TRUE(fit.window.has_value());
    if (std::abs(fit.window->best.low - roots[0]) <= fit.window->lowSem) ++inside[0];
    if (std::abs(fit.window->best.high - roots[1]) <= fit.window->highSem) ++inside[1];
  }
  const auto [lo, hi] = binomialAcceptance(kRealisations, 0.6826894921370859, 1e-3);
  for (int end = 0; end < 2; ++end) {
    EXPECT_GE(inside[end], lo) << "end " << end << ": " << inside[end] << " of " << kRealisations;
    EXPECT_LE(inside[end], hi) << "end " << end << ": " << inside[end] << " of " << kRealisations;
  }
}
