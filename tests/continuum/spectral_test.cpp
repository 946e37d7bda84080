// The Fourier pseudo-spectral momentum form (continuum/spectral.hpp): exact continuum dispersion
// relation, spectral convergence, mean rate conserved to round-off, the exact steady tanh pair,
// agreement with the finite-difference CVODE path; its periodic band preconditioner solver
// (continuum/periodic_band.hpp) against dense elimination; and the optimized N_Vector operations
// (continuum/fast_nvector.hpp) against SUNDIALS' own serial ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>
#include <tuple>

#include "continuum/fast_nvector.hpp"
#include "continuum/periodic_band.hpp"
#include "continuum/sundials_context.hpp"
#include "continuum/spectral.hpp"
#include "continuum/steady.hpp"
#include "continuum/transient.hpp"
#include "tests/continuum/problems.hpp"

namespace rheoband::continuum {
namespace {

constexpr double kPi = std::numbers::pi;

using testing::cubicProblem;

double modeAmplitude(const std::vector<double>& g, double mean, int mode) {
  const int n = static_cast<int>(g.size());
  double a = 0.0;
  for (int i = 0; i < n; ++i) a += (g[i] - mean) * std::cos(2.0 * kPi * mode * (i + 0.5) / n);
  return 2.0 * a / n;
}

// The benchmark's start (bench/continuum/continuum_bench.cpp): a band pair of the wrong width
// 1.5 w and amplitude 0.9 delta on L = 10.
std::vector<double> distortedPair(int n, double height, double w) {
  std::vector<double> g(n);
  for (int i = 0; i < n; ++i) {
    const double y = (i + 0.5) * height / n;
    g[i] = 2.0 + 0.9 * (std::tanh((y - 0.25 * height) / (1.5 * w)) -
                        std::tanh((y - 0.75 * height) / (1.5 * w)) - 1.0);
  }
  return g;
}

// Max |a_k - b_{ratio k + ratio/2}|: a on n points, b on ratio*n points (ratio odd, so the
// points of a are points of b).
double distance(const std::vector<double>& coarse, const std::vector<double>& fine) {
  const std::size_t ratio = fine.size() / coarse.size();
  EXPECT_EQ(ratio * coarse.size(), fine.size());
  EXPECT_EQ(ratio % 2, 1u);
  double d = 0.0;
  for (std::size_t k = 0; k < coarse.size(); ++k) {
    d = std::max(d, std::abs(coarse[k] - fine[ratio * k + ratio / 2]));
  }
  return d;
}

TEST(Spectral, LinearGrowthRateIsTheContinuumDispersionRelation) {
  // A Fourier mode is represented exactly, so its rate is the continuum one,
  // lambda = -(k^2 / rho) (sigma'(Gamma) + kappa k^2), for a growing and a decaying mode.
  const double kappa = 1e-2, height = 10.0, rho = 2.0;
  for (const auto& [rate, mode] : {std::pair{2.1, 3}, std::pair{2.1, 20}, std::pair{3.4, 2}}) {
    const int n = 64;
    const double k = 2.0 * kPi * mode / height, eps = 1e-4;
    std::vector<double> g0(n);
    for (int i = 0; i < n; ++i) g0[i] = rate + eps * std::cos(k * (i + 0.5) * height / n);
    const auto p = cubicProblem(kappa, height, rate);
    const double exact = -(k * k / rho) * (p.curve->slope(rate) + kappa * k * k);
    const double duration = 2.0 / std::abs(exact);  // e^{+-2}
    TransientOptions o;
    o.timeScale = rho;
    o.endTime = duration;
    o.outputTimes = {duration};
    // The tolerance is relative to g ~ Gamma, so 1e-13 of Gamma is 1e-9 of the mode; the
    // nonlinear correction is O(eps^2) relative.
    o.relativeTolerance = 1e-13;
    o.absoluteTolerance = 1e-20;
    const auto r = integrateMomentumSpectral(p, g0, o);
    ASSERT_EQ(r.snapshots.size(), 2u) << r.message;
    const double growth = std::log(modeAmplitude(r.snapshots[1], rate, mode) / eps) / duration;
    EXPECT_NEAR(growth, exact, 1e-6 * std::abs(exact)) << "rate " << rate << " mode " << mode;
  }
}

TEST(Spectral, ExactTanhPairIsSteady) {
  // g = g_m + delta [tanh((y - L/4)/w) - tanh((y - 3L/4)/w) - 1] with w = sqrt(2 kappa / a)
  // solves sigma_loc(g) - kappa g'' = Sigma* up to the tails e^{-L/(2w)} (here 1e-15).
  const double kappa = 1e-2, w = std::sqrt(2.0 * kappa), height = 70.0 * w;
  for (int n : {256, 384}) {
    std::vector<double> g(n);
    for (int i = 0; i < n; ++i) {
      const double y = (i + 0.5) * height / n;
      g[i] = 2.0 + std::tanh((y - 0.25 * height) / w) - std::tanh((y - 0.75 * height) / w) - 1.0;
    }
    const auto s = spectralStresses(cubicProblem(kappa, height, 2.0), g);
    double dev = 0.0;
    for (double v : s) dev = std::max(dev, std::abs(v - 1.0));
    EXPECT_LT(dev, n == 256 ? 1e-6 : 1e-10) << n << " points";
  }
}

TEST(Spectral, ConvergesSpectrallyAndConservesTheMeanToRoundOff) {
  const double kappa = 1e-2, height = 10.0, w = std::sqrt(2.0 * kappa);
  const auto p = cubicProblem(kappa, height, 2.0);
  TransientOptions o;
  o.endTime = 0.5;
  o.outputTimes = {0.05, 0.1, 0.2, 0.3, 0.4, 0.5};
  o.relativeTolerance = 1e-11;
  o.absoluteTolerance = 1e-13;
  const auto fine = integrateMomentumSpectral(p, distortedPair(540, height, w), o);
  ASSERT_TRUE(fine.message.empty()) << fine.message;
  std::array<double, 3> errors{};
  const std::array<int, 3> grids = {60, 108, 180};
  for (std::size_t gi = 0; gi < grids.size(); ++gi) {
    const int n = grids[gi];
    const auto g0 = distortedPair(n, height, w);
    double mean0 = 0.0;
    for (double v : g0) mean0 += v / n;
    const auto r = integrateMomentumSpectral(p, g0, o);
    ASSERT_TRUE(r.message.empty()) << r.message;
    errors[gi] = distance(r.g, fine.g);
    // Mean rate: the k = 0 mode of the right-hand side is zero; only round-off remains.
    for (double m : r.meanRate) {
      EXPECT_NEAR(m, mean0, 64.0 * std::numeric_limits<double>::epsilon() * mean0);
    }
  }
  // Faster than any fixed order: the observed order grows and exceeds 8 on the finest pair
  // (a fourth-order scheme would give 4 on both).
  const double order1 = std::log(errors[0] / errors[1]) / std::log(108.0 / 60.0);
  const double order2 = std::log(errors[1] / errors[2]) / std::log(180.0 / 108.0);
  EXPECT_GT(order2, 8.0) << "errors " << errors[0] << " " << errors[1] << " " << errors[2];
  EXPECT_GT(order2, order1);
  EXPECT_LT(errors[2], 1e-5);
}

TEST(Spectral, AgreesWithTheFiniteDifferencePath) {
  // The CVODE + KLU finite-difference momentum form converges to the same solution: its distance
  // from the spectral one (300 points, converged to ~1e-10) is its own discretization error and
  // shrinks by more than the factor 9 of second order when its grid is refined three times.
  const double kappa = 1e-2, height = 10.0, w = std::sqrt(2.0 * kappa);
  const auto p = cubicProblem(kappa, height, 2.0);
  TransientOptions o;
  o.endTime = 0.5;
  o.outputTimes = {0.5};
  o.keepSnapshots = false;
  o.relativeTolerance = 1e-10;
  o.absoluteTolerance = 1e-12;
  const auto spectral = integrateMomentumSpectral(p, distortedPair(300, height, w), o);
  ASSERT_TRUE(spectral.message.empty()) << spectral.message;
  const auto fd900 = integrateMomentum(p, distortedPair(900, height, w), o);
  const auto fd2700 = integrateMomentum(p, distortedPair(2700, height, w), o);
  const double d900 = distance(spectral.g, fd900.g);
  const double d2700 = distance(spectral.g, fd2700.g);
  EXPECT_LT(d2700, 1e-7);
  EXPECT_GT(d900 / d2700, 9.0) << d900 << " " << d2700;
}

TEST(Spectral, StressesOfATrigonometricProfileAreExactForEveryKappaForm) {
  // g = 2 + 0.5 sin(q y) + 0.2 cos(2 q y): its derivatives are known in closed form, and the
  // spectral ones are exact (to round-off) once N resolves the products' modes.
  const double height = 10.0, q = 2.0 * kPi / height;
  for (KappaForm form : {KappaForm::kConstant, KappaForm::kDhont, KappaForm::kDivergence}) {
    auto p = cubicProblem(1e-2, height, 2.0);
    p.gradient.form = form;
    p.gradient.kappaSlope = 0.5;
    const int n = 64;
    std::vector<double> g(n);
    std::vector<double> exact(n);
    for (int i = 0; i < n; ++i) {
      const double y = (i + 0.5) * height / n;
      g[i] = 2.0 + 0.5 * std::sin(q * y) + 0.2 * std::cos(2 * q * y);
      const double gy = 0.5 * q * std::cos(q * y) - 0.4 * q * std::sin(2 * q * y);
      const double gyy = -0.5 * q * q * std::sin(q * y) - 0.8 * q * q * std::cos(2 * q * y);
      exact[i] = p.curve->stress(g[i]) - p.gradient.kappa(g[i]) * gyy;
      if (form == KappaForm::kDivergence) exact[i] -= p.gradient.kappaPrime(g[i]) * gy * gy;
    }
    const auto s = spectralStresses(p, g);
    for (int i = 0; i < n; ++i) EXPECT_NEAR(s[i], exact[i], 1e-13) << kappaFormName(form) << i;
  }
}

TEST(Spectral, NonConstantKappaFormsAgreeWithTheFiniteDifferencePath) {
  // The kappa(g) forms go through the generic right-hand side and Jacobian-vector product.
  const double height = 10.0, w = std::sqrt(2.0 * 1e-2);
  for (KappaForm form : {KappaForm::kDhont, KappaForm::kDivergence}) {
    auto p = cubicProblem(1e-2, height, 2.0);
    p.gradient.form = form;
    p.gradient.kappaSlope = 0.5;
    TransientOptions o;
    o.endTime = 0.2;
    o.outputTimes = {0.2};
    o.keepSnapshots = false;
    o.relativeTolerance = 1e-10;
    o.absoluteTolerance = 1e-12;
    const auto spectral = integrateMomentumSpectral(p, distortedPair(300, height, w), o);
    ASSERT_TRUE(spectral.message.empty()) << spectral.message;
    const auto fd = integrateMomentum(p, distortedPair(2700, height, w), o);
    EXPECT_LT(distance(spectral.g, fd.g), 1e-6) << kappaFormName(form);
    for (double m : spectral.meanRate) {
      EXPECT_NEAR(m, spectral.meanRate.front(), 64.0 * std::numeric_limits<double>::epsilon() * 2.0);
    }
  }
}

TEST(Spectral, RejectsTooFewPoints) {
  EXPECT_THROW(integrateMomentumSpectral(cubicProblem(1e-2, 10.0, 2.0), std::vector<double>(8, 2.0), {}),
               std::invalid_argument);
}

// Dense Gaussian elimination with partial pivoting, the independent check of the band solver.
std::vector<double> denseSolve(std::vector<std::vector<double>> a, std::vector<double> b) {
  const int n = static_cast<int>(b.size());
  for (int k = 0; k < n; ++k) {
    int piv = k;
    for (int r = k + 1; r < n; ++r) {
      if (std::abs(a[r][k]) > std::abs(a[piv][k])) piv = r;
    }
    std::swap(a[k], a[piv]);
    std::swap(b[k], b[piv]);
    for (int r = k + 1; r < n; ++r) {
      const double f = a[r][k] / a[k][k];
      for (int c = k; c < n; ++c) a[r][c] -= f * a[k][c];
      b[r] -= f * b[k];
    }
  }
  for (int k = n - 1; k >= 0; --k) {
    for (int c = k + 1; c < n; ++c) b[k] -= a[k][c] * b[c];
    b[k] /= a[k][k];
  }
  return b;
}

TEST(PeriodicBand, SolvesLikeDenseEliminationWithPivoting) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // p = 4 (the register-window path used by the spectral preconditioner) and p = 2 (generic);
  // diagonal weights 10 (dominant) and 0.05 (the band LU must interchange rows).
  for (const auto& [n, p, diag] : {std::tuple{13, 4, 10.0}, std::tuple{40, 4, 0.05},
                                   std::tuple{217, 4, 0.05}, std::tuple{9, 2, 0.05},
                                   std::tuple{64, 2, 10.0}}) {
    PeriodicBandSolver solver(n, p);
    std::vector<std::vector<double>> dense(n, std::vector<double>(n, 0.0));
    for (int i = 0; i < n; ++i) {
      for (int d = -p; d <= p; ++d) {
        const double v = u(rng) + (d == 0 ? diag : 0.0);
        solver.at(i, d) = v;
        dense[i][((i + d) % n + n) % n] = v;
      }
    }
    ASSERT_TRUE(solver.factor());
    std::vector<double> b(n), x(n);
    for (double& v : b) v = u(rng);
    solver.solve(b.data(), x.data());
    const auto ref = denseSolve(dense, b);
    double scale = 0.0, diff = 0.0;
    for (int i = 0; i < n; ++i) {
      scale = std::max(scale, std::abs(ref[i]));
      diff = std::max(diff, std::abs(x[i] - ref[i]));
    }
    EXPECT_LT(diff, 1e-11 * scale) << "n " << n << " p " << p << " diag " << diag;
    // In place gives the same answer.
    solver.solve(b.data(), b.data());
    for (int i = 0; i < n; ++i) EXPECT_EQ(b[i], x[i]);
  }
  EXPECT_THROW(PeriodicBandSolver(12, 4), std::invalid_argument);
}

TEST(FastVector, MatchesTheSerialOperations) {
  detail::Context ctx;
  const int n = 1001;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  auto make = [&](bool fast) {
    return fast ? detail::newFastSerial(n, ctx) : N_VNew_Serial(n, ctx);
  };
  N_Vector xs = make(false), ys = make(false), ws = make(false), zs = make(false);
  N_Vector xf = make(true), yf = make(true), wf = make(true), zf = make(true);
  for (int i = 0; i < n; ++i) {
    const double x = u(rng), y = u(rng), w = std::abs(u(rng)) + 0.1;
    NV_Ith_S(xs, i) = NV_Ith_S(xf, i) = x;
    NV_Ith_S(ys, i) = NV_Ith_S(yf, i) = y;
    NV_Ith_S(ws, i) = NV_Ith_S(wf, i) = w;
  }
  NV_Ith_S(xs, 7) = NV_Ith_S(xf, 7) = 0.0;  // for InvTest
  auto same = [&](const char* what) {
    for (int i = 0; i < n; ++i) {
      ASSERT_NEAR(NV_Ith_S(zf, i), NV_Ith_S(zs, i), 1e-15 * (1.0 + std::abs(NV_Ith_S(zs, i))))
          << what << " at " << i;
    }
  };
  auto close = [](double a, double b) { return std::abs(a - b) <= 1e-13 * std::abs(b); };
  N_VLinearSum(0.3, xs, -1.7, ys, zs);
  N_VLinearSum(0.3, xf, -1.7, yf, zf);
  same("LinearSum");
  N_VProd(xs, ys, zs);
  N_VProd(xf, yf, zf);
  same("Prod");
  N_VDiv(xs, ws, zs);
  N_VDiv(xf, wf, zf);
  same("Div");
  N_VScale(-2.5, xs, zs);
  N_VScale(-2.5, xf, zf);
  same("Scale");
  N_VAbs(xs, zs);
  N_VAbs(xf, zf);
  same("Abs");
  N_VInv(ws, zs);
  N_VInv(wf, zf);
  same("Inv");
  N_VAddConst(xs, 0.25, zs);
  N_VAddConst(xf, 0.25, zf);
  same("AddConst");
  N_VCompare(1.0, xs, zs);
  N_VCompare(1.0, xf, zf);
  same("Compare");
  EXPECT_EQ(N_VInvTest(xs, zs), N_VInvTest(xf, zf));
  EXPECT_TRUE(close(N_VDotProd(xf, yf), N_VDotProd(xs, ys)));
  EXPECT_TRUE(close(N_VMaxNorm(xf), N_VMaxNorm(xs)));
  EXPECT_TRUE(close(N_VWrmsNorm(xf, wf), N_VWrmsNorm(xs, ws)));
  EXPECT_TRUE(close(N_VWrmsNormMask(xf, wf, yf), N_VWrmsNormMask(xs, ws, ys)));
  EXPECT_TRUE(close(N_VMin(xf), N_VMin(xs)));
  EXPECT_TRUE(close(N_VWL2Norm(xf, wf), N_VWL2Norm(xs, ws)));
  EXPECT_TRUE(close(N_VL1Norm(xf), N_VL1Norm(xs)));
  // Fused operations against their definitions, with z aliasing X_0 as CVODE does.
  double c[5] = {0.5, -1.25, 2.0, 0.75, -0.3};
  for (int nv = 1; nv <= 5; ++nv) {
    N_Vector xsf[5] = {zf, xf, yf, wf, xf};
    N_VScale(1.0, yf, zf);
    std::vector<double> expect(n);
    for (int i = 0; i < n; ++i) {
      double e = c[0] * NV_Ith_S(yf, i);
      for (int k = 1; k < nv; ++k) e += c[k] * NV_Ith_S(xsf[k], i);
      expect[i] = e;
    }
    ASSERT_EQ(N_VLinearCombination(nv, c, xsf, zf), 0);
    for (int i = 0; i < n; ++i) ASSERT_NEAR(NV_Ith_S(zf, i), expect[i], 1e-14) << nv;
  }
  N_Vector ysf[2] = {yf, wf};
  N_Vector z2[2] = {zf, N_VClone(zf)};
  double a[2] = {1.5, -0.5};
  ASSERT_EQ(N_VScaleAddMulti(2, a, xf, ysf, z2), 0);
  for (int i = 0; i < n; ++i) {
    ASSERT_DOUBLE_EQ(NV_Ith_S(z2[1], i), -0.5 * NV_Ith_S(xf, i) + NV_Ith_S(wf, i));
  }
  double d[2];
  ASSERT_EQ(N_VDotProdMulti(2, xf, ysf, d), 0);
  EXPECT_TRUE(close(d[0], N_VDotProd(xs, ys)));
  EXPECT_TRUE(close(d[1], N_VDotProd(xs, ws)));
  // Clones keep the fast operations.
  EXPECT_EQ(z2[1]->ops->nvdotprod, xf->ops->nvdotprod);
  EXPECT_NE(xs->ops->nvdotprod, xf->ops->nvdotprod);
  for (N_Vector v : {xs, ys, ws, zs, xf, yf, wf, zf, z2[1]}) N_VDestroy(v);
}

}  // namespace
}  // namespace rheoband::continuum
