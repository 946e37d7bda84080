#include "continuum/spectral.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

#include <cvode/cvode.h>
#include <fftw3.h>
#include <sunlinsol/sunlinsol_spgmr.h>

#include "continuum/fast_nvector.hpp"
#include "continuum/periodic_band.hpp"
#include "continuum/stencil.hpp"
#include "continuum/sundials_context.hpp"
#include "continuum/transient_output.hpp"

namespace rheoband::continuum {

namespace {

using Clock = std::chrono::steady_clock;

// One real-to-complex / complex-to-real pair of plans on fixed buffers.
class Fft {
 public:
  explicit Fft(int n)
      : n_(n), r_(fftw_alloc_real(static_cast<std::size_t>(n))),
        c_(fftw_alloc_complex(static_cast<std::size_t>(n / 2 + 1))) {
    if (r_ == nullptr || c_ == nullptr) throw std::runtime_error("fftw_alloc failed");
    forward_ = fftw_plan_dft_r2c_1d(n, r_, c_, FFTW_ESTIMATE);
    backward_ = fftw_plan_dft_c2r_1d(n, c_, r_, FFTW_ESTIMATE);
    if (forward_ == nullptr || backward_ == nullptr) throw std::runtime_error("fftw_plan failed");
  }
  ~Fft() {
    fftw_destroy_plan(forward_);
    fftw_destroy_plan(backward_);
    fftw_free(r_);
    fftw_free(c_);
  }
  Fft(const Fft&) = delete;
  Fft& operator=(const Fft&) = delete;
  double* real() { return r_; }
  std::complex<double>* spectrum() { return reinterpret_cast<std::complex<double>*>(c_); }
  void forward() { fftw_execute(forward_); }    // real() -> spectrum()
  void backward() { fftw_execute(backward_); }  // spectrum() -> real() (unnormalized)
  int modes() const { return n_ / 2 + 1; }

 private:
  int n_;
  double* r_;
  fftw_complex* c_;
  fftw_plan forward_ = nullptr, backward_ = nullptr;
};

struct SpectralData {
  SpectralData(const SteadyProblem& p, int points, double timeScale)
      : n(points), rho(timeScale), h(p.height / points), curve(*p.curve), gradient(p.gradient),
        constantKappa(p.gradient.form == KappaForm::kConstant), k(points / 2 + 1),
        k2(points / 2 + 1), fft(points), hat(points / 2 + 1), d1(points), d2(points), a(points),
        kap(points), b(points), stencil(curve, gradient, h), gExt(points + 4), rows(points),
        band(points, 4) {
    for (int m = 0; m <= n / 2; ++m) {
      const double km = 2.0 * std::numbers::pi * m / p.height;
      k2[m] = km * km;
      // The Nyquist mode of an odd derivative of a real interpolant is zero.
      k[m] = (2 * m == n) ? 0.0 : km;
    }
  }
  int n;
  double rho, h;
  const FlowCurve& curve;
  Gradient gradient;
  bool constantKappa;
  std::vector<double> k, k2;
  Fft fft;
  std::vector<std::complex<double>> hat;
  std::vector<double> d1, d2;     // physical scratch: first and second derivative
  std::vector<double> a, kap, b;  // linearization: ds = a v - kap v'' - b v'
  // Preconditioner: I - gamma J_FD (fourth-order differences, periodic band of half-width 4).
  StressStencil stencil;
  std::vector<double> gExt;
  std::vector<std::array<double, 5>> rows;
  PeriodicBandSolver band;
  long precEvaluations = 0;

  // x (physical) -> dx, ddx (either may be null): exact derivatives of the interpolant.
  void derivatives(const double* x, double* dx, double* ddx) {
    std::copy(x, x + n, fft.real());
    fft.forward();
    std::copy(fft.spectrum(), fft.spectrum() + fft.modes(), hat.begin());
    const double inv = 1.0 / n;
    if (dx != nullptr) {
      for (int m = 0; m < fft.modes(); ++m) {
        fft.spectrum()[m] = std::complex<double>(0.0, k[m] * inv) * hat[m];
      }
      fft.backward();
      std::copy(fft.real(), fft.real() + n, dx);
    }
    if (ddx != nullptr) {
      for (int m = 0; m < fft.modes(); ++m) fft.spectrum()[m] = -k2[m] * inv * hat[m];
      fft.backward();
      std::copy(fft.real(), fft.real() + n, ddx);
    }
  }

  void stresses(const double* g, double* s) {
    const bool div = gradient.form == KappaForm::kDivergence;
    derivatives(g, div ? d1.data() : nullptr, d2.data());
    for (int j = 0; j < n; ++j) {
      s[j] = curve.stress(g[j]) - gradient.kappa(g[j]) * d2[j];
      if (div) s[j] -= gradient.kappaPrime(g[j]) * d1[j] * d1[j];
    }
  }

  // out = D2 x / rho with the mean mode removed, x in fft.real() on entry.
  void secondDerivativeOfReal(double* out) {
    fft.forward();
    const double scale = 1.0 / (rho * n);
    auto* c = fft.spectrum();
    c[0] = 0.0;
    for (int m = 1; m < fft.modes(); ++m) c[m] *= -k2[m] * scale;
    fft.backward();
    std::copy(fft.real(), fft.real() + n, out);
  }

  // f = D2 s(g) / rho.
  void rhs(const double* g, double* f) {
    if (constantKappa) {
      // f^ = (-k^2 FFT(sigma(g)) - kappa k^4 g^) / rho: three transforms.
      std::copy(g, g + n, fft.real());
      fft.forward();
      std::copy(fft.spectrum(), fft.spectrum() + fft.modes(), hat.begin());
      for (int j = 0; j < n; ++j) fft.real()[j] = curve.stress(g[j]);
      combineWithFourthDerivative(f);
      return;
    }
    stresses(g, fft.real());
    secondDerivativeOfReal(f);
  }

  // fft.real() holds p, hat holds x^: out = D2 (p - kappa D2 x) / rho (constant kappa).
  void combineWithFourthDerivative(double* out) {
    fft.forward();
    const double scale = 1.0 / (rho * n);
    const double kappa = gradient.kappa0;
    auto* c = fft.spectrum();
    c[0] = 0.0;
    for (int m = 1; m < fft.modes(); ++m) {
      c[m] = -k2[m] * scale * (c[m] + kappa * k2[m] * hat[m]);
    }
    fft.backward();
    std::copy(fft.real(), fft.real() + n, out);
  }

  void linearize(const double* g) {
    const bool div = gradient.form == KappaForm::kDivergence;
    if (!constantKappa) derivatives(g, div ? d1.data() : nullptr, d2.data());
    for (int j = 0; j < n; ++j) {
      a[j] = curve.slope(g[j]);
      kap[j] = gradient.kappa(g[j]);
      b[j] = 0.0;
      if (!constantKappa) {
        a[j] -= gradient.kappaPrime(g[j]) * d2[j];
        if (div) b[j] = 2.0 * gradient.kappaPrime(g[j]) * d1[j];
      }
    }
  }

  // Jv = D2 (a v - kap v'' - b v') / rho at the last linearization.
  void jacobianTimes(const double* v, double* jv) {
    if (constantKappa) {
      std::copy(v, v + n, fft.real());
      fft.forward();
      std::copy(fft.spectrum(), fft.spectrum() + fft.modes(), hat.begin());
      for (int j = 0; j < n; ++j) fft.real()[j] = a[j] * v[j];
      combineWithFourthDerivative(jv);
      return;
    }
    const bool div = gradient.form == KappaForm::kDivergence;
    derivatives(v, div ? d1.data() : nullptr, d2.data());
    for (int j = 0; j < n; ++j) {
      fft.real()[j] = a[j] * v[j] - kap[j] * d2[j] - (div ? b[j] * d1[j] : 0.0);
    }
    secondDerivativeOfReal(jv);
  }

  // The FD Jacobian rows d s_i / d g_{i+o} at g (fourth-order stencil, periodic).
  void fdRows(const double* g) {
    std::copy(g, g + n, gExt.begin() + 2);
    gExt[0] = gExt[n];
    gExt[1] = gExt[n + 1];
    gExt[n + 2] = gExt[2];
    gExt[n + 3] = gExt[3];
    for (int i = 0; i < n; ++i) rows[i] = stencil.jacobian(&gExt[i]);
    ++precEvaluations;
  }

  // P = I - gamma J_FD, J_FD = D2_FD (d s / d g) / rho (periodic band of half-width 4).
  void assemble(double gamma) {
    static constexpr std::array<double, 5> kC = {-1.0, 16.0, -30.0, 16.0, -1.0};
    const double scale = gamma / (12.0 * h * h * rho);
    for (int i = 0; i < n; ++i) {
      for (int d = -4; d <= 4; ++d) band.at(i, d) = d == 0 ? 1.0 : 0.0;
      for (int q = -2; q <= 2; ++q) {
        const auto& row = rows[((i + q) % n + n) % n];
        for (int o = -2; o <= 2; ++o) band.at(i, q + o) -= scale * kC[q + 2] * row[o + 2];
      }
    }
  }
};

int spectralRhs(sunrealtype, N_Vector y, N_Vector f, void* data) {
  auto& d = *static_cast<SpectralData*>(data);
  d.rhs(N_VGetArrayPointer(y), N_VGetArrayPointer(f));
  const double* fv = N_VGetArrayPointer(f);
  for (int j = 0; j < d.n; ++j) {
    if (!std::isfinite(fv[j])) return 1;
  }
  return 0;
}

int spectralJtSetup(sunrealtype, N_Vector y, N_Vector, void* data) {
  static_cast<SpectralData*>(data)->linearize(N_VGetArrayPointer(y));
  return 0;
}

int spectralJtimes(N_Vector v, N_Vector jv, sunrealtype, N_Vector, N_Vector, void* data,
                   N_Vector) {
  static_cast<SpectralData*>(data)->jacobianTimes(N_VGetArrayPointer(v), N_VGetArrayPointer(jv));
  return 0;
}

int spectralPrecSetup(sunrealtype, N_Vector y, N_Vector, sunbooleantype jok,
                      sunbooleantype* jcur, sunrealtype gamma, void* data) {
  auto& d = *static_cast<SpectralData*>(data);
  if (!jok) {
    d.fdRows(N_VGetArrayPointer(y));
    *jcur = SUNTRUE;
  } else {
    *jcur = SUNFALSE;
  }
  d.assemble(gamma);
  return d.band.factor() ? 0 : 1;
}

int spectralPrecSolve(sunrealtype, N_Vector, N_Vector, N_Vector r, N_Vector z, sunrealtype,
                      sunrealtype, int, void* data) {
  static_cast<SpectralData*>(data)->band.solve(N_VGetArrayPointer(r), N_VGetArrayPointer(z));
  return 0;
}

void silentCvode(int, const char*, const char*, char*, void*) {}

}  // namespace

std::vector<double> spectralStresses(const SteadyProblem& problem, const std::vector<double>& g) {
  const int n = static_cast<int>(g.size());
  SpectralData d(problem, n, 1.0);
  std::vector<double> s(n);
  d.stresses(g.data(), s.data());
  return s;
}

TransientResult integrateMomentumSpectral(const SteadyProblem& problem, std::vector<double> g0,
                                          const TransientOptions& o) {
  const auto start = Clock::now();
  if (g0.size() < 16) {
    throw std::invalid_argument("the spectral transient needs at least 16 points, got " +
                                std::to_string(g0.size()));
  }
  SteadyProblem p = problem;
  const int n = static_cast<int>(g0.size());
  double mean0 = 0.0;
  for (double v : g0) mean0 += v / n;
  p.rate = mean0;
  validateProblem(p);
  SpectralData d(p, n, o.timeScale);
  const double sScale = transientStressScale(p, g0);
  const double gScale = transientRateScale(g0);

  detail::Context ctx;
  detail::Vector y(detail::newFastSerial(n, ctx));
  double* yv = N_VGetArrayPointer(y.get());
  std::copy(g0.begin(), g0.end(), yv);

  detail::LinearSolver gmres(SUNLinSol_SPGMR(y.get(), SUN_PREC_LEFT, 10, ctx));

  void* cv = CVodeCreate(CV_BDF, ctx);
  struct CvGuard {
    void* mem;
    ~CvGuard() { CVodeFree(&mem); }
  } guard{cv};
  detail::check(CVodeInit(cv, spectralRhs, 0.0, y.get()), "CVodeInit");
  detail::check(CVodeSStolerances(cv, o.relativeTolerance, o.absoluteTolerance * gScale),
                "CVodeSStolerances");
  detail::check(CVodeSetUserData(cv, &d), "CVodeSetUserData");
  detail::check(CVodeSetLinearSolver(cv, gmres.get(), nullptr), "CVodeSetLinearSolver");
  detail::check(CVodeSetJacTimes(cv, spectralJtSetup, spectralJtimes), "CVodeSetJacTimes");
  detail::check(CVodeSetPreconditioner(cv, spectralPrecSetup, spectralPrecSolve),
                "CVodeSetPreconditioner");
  detail::check(CVodeSetMaxNumSteps(cv, o.maxSteps), "CVodeSetMaxNumSteps");
  detail::check(CVodeSetErrHandlerFn(cv, silentCvode, nullptr), "CVodeSetErrHandlerFn");
  // GMRES stops at epslin times the Newton tolerance. With CVODE's default 0.05 the residual
  // left in the stiff modes of some grids fed the local error estimate: at 256 points and
  // rtol 1e-9, 2970 steps of 1.7e-4 instead of about 250 (no test failures; measured with
  // CVodePrintAllStats). 0.01 removed it on every grid and tolerance of the benchmark.
  detail::check(CVodeSetEpsLin(cv, 0.01), "CVodeSetEpsLin");

  TransientResult r;
  std::vector<double> s(n);
  auto record = [&](double t) {
    d.stresses(yv, s.data());
    double mean = 0.0, sm = 0.0;
    for (int j = 0; j < n; ++j) {
      mean += yv[j] / n;
      sm += s[j] / n;
    }
    double res = 0.0;
    for (double v : s) res = std::max(res, std::abs(v - sm));
    r.times.push_back(t);
    r.stress.push_back(sm);
    r.meanRate.push_back(mean);
    r.residual.push_back(res / sScale);
    if (o.keepSnapshots) r.snapshots.emplace_back(yv, yv + n);
  };
  advanceThroughOutputs(
      o, "CVODE", [&](double tout, double& t) { return CVode(cv, tout, y.get(), &t, CV_NORMAL); },
      record, r);
  long steps = 0, fe = 0, li = 0;
  CVodeGetNumSteps(cv, &steps);
  CVodeGetNumRhsEvals(cv, &fe);
  CVodeGetNumLinIters(cv, &li);
  r.steps = steps;
  r.residualEvaluations = fe;
  r.jacobianEvaluations = d.precEvaluations;
  r.linearIterations = li;
  r.g.assign(yv, yv + n);
  r.y.resize(n);
  for (int j = 0; j < n; ++j) r.y[j] = (j + 0.5) * d.h;
  r.wallSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

}  // namespace rheoband::continuum
