// Two-field transient on the full period (docs/continuum.md): momentum and continuity,
//   rho du/dt  = d sigma_xy / dy,          sigma_xy = sigma(gdot, phi) - kappa gdot''
//   dphi/dt    = d/dy [M dQ/dy],           Q        = P(gdot, phi) - kappa_phi phi''
// with gdot = Gamma + du/dy and a constant mobility M (particles move down the gradient of the
// normal stress Q). N cells of width h; u at the nodes (node i is the left edge of cell i),
// gdot_i = Gamma + (u_{i+1} - u_i)/h, so mean(gdot) = Gamma exactly; phi at the cells in flux
// form, dphi_i/dt = M (Q_{i+1} - 2 Q_i + Q_{i-1}) / h^2, so mean(phi) is conserved to round-off.
// CVODE BDF with a dense difference-quotient Jacobian (2N unknowns; the periodic corners make
// the matrix non-banded, and the grids of this path are small).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "continuum/sundials_context.hpp"
#include "continuum/two_field.hpp"

namespace rheoband::continuum {

namespace {

struct PeriodicFields {
  const TwoFieldProblem* problem = nullptr;
  const TwoFieldTransientOptions* options = nullptr;
  int n = 0;
  double h = 0.0;
  std::vector<double> g, s, q;

  int wrap(int i) const { return (i % n + n) % n; }
  double d2(const double* v, int i) const {
    return (16.0 * (v[wrap(i - 1)] + v[wrap(i + 1)]) - (v[wrap(i - 2)] + v[wrap(i + 2)]) -
            30.0 * v[i]) /
           (12.0 * h * h);
  }
  // y = (u_0 .. u_{N-1}, phi_0 .. phi_{N-1}).
  void fill(const double* y) {
    const double* u = y;
    const double* phi = y + n;
    for (int i = 0; i < n; ++i) g[i] = problem->rate + (u[wrap(i + 1)] - u[i]) / h;
    for (int i = 0; i < n; ++i) {
      SurfaceValue sv, pv;
      problem->surface->evaluate(g[i], phi[i], sv, pv);
      s[i] = sv.value - problem->kappa * d2(g.data(), i);
      q[i] = pv.value - problem->kappaPhi * d2(phi, i);
    }
  }
};

int rhsFn(sunrealtype, N_Vector yv, N_Vector dv, void* data) {
  auto& f = *static_cast<PeriodicFields*>(data);
  f.fill(N_VGetArrayPointer(yv));
  double* d = N_VGetArrayPointer(dv);
  const double rho = f.options->density, mob = f.options->mobility;
  for (int i = 0; i < f.n; ++i) {
    d[i] = (f.s[i] - f.s[f.wrap(i - 1)]) / (rho * f.h);
    d[f.n + i] = mob * (f.q[f.wrap(i + 1)] - 2.0 * f.q[i] + f.q[f.wrap(i - 1)]) / (f.h * f.h);
  }
  for (int i = 0; i < 2 * f.n; ++i) {
    if (!std::isfinite(d[i])) return 1;  // recoverable: CVODE retries with a smaller step
  }
  return 0;
}

void silentErrors(int, const char*, const char*, char*, void*) {}

}  // namespace

TwoFieldTransientResult integrateTwoField(const TwoFieldProblem& p, const std::vector<double>& g0,
                                          const std::vector<double>& phi0,
                                          const TwoFieldTransientOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  validateTwoField(p);
  const int n = static_cast<int>(g0.size());
  if (n < 16 || phi0.size() != g0.size()) {
    throw std::invalid_argument("integrateTwoField: need at least 16 cells and as many densities "
                                "as rates");
  }
  if (!(opt.density > 0.0) || !(opt.mobility > 0.0)) {
    throw std::invalid_argument("integrateTwoField: density and mobility must be > 0");
  }
  PeriodicFields f;
  f.problem = &p;
  f.options = &opt;
  f.n = n;
  f.h = p.height / n;
  f.g.assign(n, 0.0);
  f.s.assign(n, 0.0);
  f.q.assign(n, 0.0);

  detail::Context ctx;
  detail::Vector y(N_VNew_Serial(2 * n, ctx));
  detail::Vector atol(N_VNew_Serial(2 * n, ctx));
  {
    double gm = 0.0;
    for (double v : g0) gm += v / n;
    double* yd = N_VGetArrayPointer(y.get());
    double* at = N_VGetArrayPointer(atol.get());
    double u = 0.0;
    for (int i = 0; i < n; ++i) {
      yd[i] = u;
      u += f.h * (g0[i] - gm);
      yd[n + i] = phi0[i];
      at[i] = opt.absoluteTolerance * std::max(std::abs(p.rate), 1e-300) * p.height;
      at[n + i] = opt.absoluteTolerance * std::max(std::abs(p.phiMean), 1e-300);
    }
  }
  SurfaceValue sv, pv;
  p.surface->evaluate(p.rate, p.phiMean, sv, pv);
  const double stressScale = std::max(std::abs(sv.value), 1e-300);
  const double pressureScale = std::max(std::abs(pv.value), 1e-300);

  void* cv = CVodeCreate(CV_BDF, ctx);
  struct CvDeleter {
    void* mem;
    ~CvDeleter() { CVodeFree(&mem); }
  } guard{cv};
  detail::Matrix mat(SUNDenseMatrix(2 * n, 2 * n, ctx));
  detail::LinearSolver ls(SUNLinSol_Dense(y.get(), mat.get(), ctx));
  detail::check(CVodeInit(cv, rhsFn, 0.0, y.get()), "CVodeInit");
  detail::check(CVodeSVtolerances(cv, opt.relativeTolerance, atol.get()), "CVodeSVtolerances");
  detail::check(CVodeSetUserData(cv, &f), "CVodeSetUserData");
  detail::check(CVodeSetLinearSolver(cv, ls.get(), mat.get()), "CVodeSetLinearSolver");
  detail::check(CVodeSetMaxNumSteps(cv, opt.maxSteps), "CVodeSetMaxNumSteps");
  detail::check(CVodeSetErrHandlerFn(cv, silentErrors, nullptr), "CVodeSetErrHandlerFn");

  std::vector<double> outputs = opt.outputTimes;
  if (outputs.empty()) {
    const double t0 = opt.endTime * 1e-6;
    for (int k = 0; k < 48; ++k) outputs.push_back(t0 * std::pow(opt.endTime / t0, k / 47.0));
  }
  TwoFieldTransientResult r;
  auto record = [&](double t) {
    const double* yd = N_VGetArrayPointer(y.get());
    f.fill(yd);
    double sMean = 0.0, qMean = 0.0, gMean = 0.0, phiMean = 0.0;
    for (int i = 0; i < n; ++i) {
      sMean += f.s[i] / n;
      qMean += f.q[i] / n;
      gMean += f.g[i] / n;
      phiMean += yd[n + i] / n;
    }
    const auto [sMin, sMax] = std::minmax_element(f.s.begin(), f.s.end());
    const auto [qMin, qMax] = std::minmax_element(f.q.begin(), f.q.end());
    const auto [pMin, pMax] = std::minmax_element(yd + n, yd + 2 * n);
    r.times.push_back(t);
    r.stress.push_back(sMean);
    r.pressure.push_back(qMean);
    r.meanRate.push_back(gMean);
    r.meanPhi.push_back(phiMean);
    r.phiContrast.push_back(*pMax - *pMin);
    const double res = std::max((*sMax - *sMin) / stressScale, (*qMax - *qMin) / pressureScale);
    r.residual.push_back(res);
    return res;
  };
  record(0.0);
  double t = 0.0;
  for (double tout : outputs) {
    if (tout <= t) continue;
    const int flag = CVode(cv, tout, y.get(), &t, CV_NORMAL);
    if (flag < 0) {
      r.message = "CVODE failed with flag " + std::to_string(flag) + " at t = " + std::to_string(t);
      break;
    }
    const double res = record(t);
    if (opt.steadyTolerance > 0.0 && res < opt.steadyTolerance) {
      r.reachedSteady = true;
      break;
    }
  }
  long steps = 0;
  CVodeGetNumSteps(cv, &steps);
  r.steps = steps;
  const double* yd = N_VGetArrayPointer(y.get());
  f.fill(yd);
  r.g = f.g;
  r.phi.assign(yd + n, yd + 2 * n);
  r.y.resize(n);
  for (int i = 0; i < n; ++i) r.y[i] = (i + 0.5) * f.h;
  if (r.message.empty()) {
    r.message = r.reachedSteady ? "reached the steady tolerance" : "ran to the end time";
  }
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace rheoband::continuum
