#include "continuum/periodic.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <kinsol/kinsol.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "continuum/stencil.hpp"
#include "continuum/sundials_context.hpp"

namespace rheoband::continuum {

namespace {

struct Full {
  const StressStencil* stencil = nullptr;
  int n = 0;
  double rate = 0.0;
  double mid = 0.0;
  std::vector<double> phaseWeight;  // sin(2 pi (y_i - y_c)/L): the band centre stays at y_c
  double border = 1.0;  // scale of the mean and phase rows, kappa / h^2: keeps KLU's pivots balanced
  std::vector<double> gExt;
  void fill(const double* x) {
    std::copy(x, x + n, gExt.begin() + 2);
    gExt[0] = gExt[n];
    gExt[1] = gExt[n + 1];
    gExt[n + 2] = gExt[2];
    gExt[n + 3] = gExt[3];
  }
};

int fullResidual(N_Vector xv, N_Vector fv, void* data) {
  auto& d = *static_cast<Full*>(data);
  const double* x = N_VGetArrayPointer(xv);
  double* f = N_VGetArrayPointer(fv);
  const int n = d.n;
  d.fill(x);
  const double sigma = x[n], c = x[n + 1];
  double mean = 0.0;
  for (int i = 0; i < n; ++i) {
    f[i] = d.stencil->stress(&d.gExt[i]) - sigma + c * d.stencil->firstDerivative(&d.gExt[i]);
    mean += x[i] / n;
  }
  f[n] = d.border * n * (mean - d.rate);
  double phase = 0.0;
  for (int i = 0; i < n; ++i) phase += d.phaseWeight[i] * (x[i] - d.rate);
  f[n + 1] = d.border * phase;
  for (int i = 0; i < n + 2; ++i) {
    if (!std::isfinite(f[i])) return 1;
  }
  return 0;
}

int fullJacobian(N_Vector xv, N_Vector, SUNMatrix jac, void* data, N_Vector, N_Vector) {
  auto& d = *static_cast<Full*>(data);
  const int n = d.n;
  const double* x = N_VGetArrayPointer(xv);
  d.fill(x);
  const double c = x[n + 1];
  const double h = d.stencil->h();
  static constexpr std::array<double, 5> kD1 = {1.0 / 12, -8.0 / 12, 0.0, 8.0 / 12, -1.0 / 12};
  std::vector<std::array<double, 5>> rows(n);
  for (int i = 0; i < n; ++i) {
    rows[i] = d.stencil->jacobian(&d.gExt[i]);
    for (int o = 0; o < 5; ++o) rows[i][o] += c * kD1[o] / h;
  }
  // CSC, columns g_0..g_{N-1}, Sigma, c; rows sorted within each column.
  sunindextype* colptr = SUNSparseMatrix_IndexPointers(jac);
  sunindextype* rowval = SUNSparseMatrix_IndexValues(jac);
  double* val = SUNSparseMatrix_Data(jac);
  sunindextype nz = 0;
  for (int j = 0; j < n; ++j) {
    colptr[j] = nz;
    std::array<std::pair<int, double>, 5> e;
    for (int o = -2; o <= 2; ++o) {
      const int i = ((j - o) % n + n) % n;
      e[o + 2] = {i, rows[i][o + 2]};
    }
    std::sort(e.begin(), e.end());
    for (const auto& [i, v] : e) {
      rowval[nz] = i;
      val[nz++] = v;
    }
    rowval[nz] = n;
    val[nz++] = d.border;
    rowval[nz] = n + 1;
    val[nz++] = d.border * d.phaseWeight[j];
  }
  colptr[n] = nz;
  for (int i = 0; i < n; ++i) {
    rowval[nz] = i;
    val[nz++] = -1.0;
  }
  colptr[n + 1] = nz;
  for (int i = 0; i < n; ++i) {
    rowval[nz] = i;
    val[nz++] = d.stencil->firstDerivative(&d.gExt[i]);
  }
  colptr[n + 2] = nz;
  return 0;
}

void silent(int, const char*, const char*, char*, void*) {}

}  // namespace

PeriodicResult solvePeriodic(const SteadyProblem& problem, const std::vector<double>& g0,
                             double bandCentre, double tolerance) {
  const int n = static_cast<int>(g0.size());
  if (n < 16) throw std::invalid_argument("solvePeriodic needs at least 16 cells");
  validateProblem(problem);
  const auto b = equalAreaPair(*problem.curve, problem.gradient, problem.rate);
  if (!b) throw std::invalid_argument("solvePeriodic: the flow curve has no equal-area pair");
  StressStencil stencil(*problem.curve, problem.gradient, problem.height / n);
  Full d;
  d.stencil = &stencil;
  d.n = n;
  d.rate = problem.rate;
  d.mid = 0.5 * (b->rateLow + b->rateHigh);
  d.phaseWeight.resize(n);
  for (int i = 0; i < n; ++i) {
    d.phaseWeight[i] = std::sin(2.0 * std::numbers::pi * ((i + 0.5) / n - bandCentre / problem.height));
  }
  d.gExt.assign(n + 4, problem.rate);
  const double h = problem.height / n;
  d.border = problem.gradient.kappa(d.mid) / (h * h);

  detail::Context ctx;
  detail::Vector x(N_VNew_Serial(n + 2, ctx));
  detail::Vector uScale(N_VNew_Serial(n + 2, ctx));
  detail::Vector fScale(N_VNew_Serial(n + 2, ctx));
  double* xd = N_VGetArrayPointer(x.get());
  std::copy(g0.begin(), g0.end(), xd);
  xd[n] = b->stress;
  xd[n + 1] = 0.0;
  const double deltaG = b->rateHigh - b->rateLow;
  const double stressScale =
      std::max({std::abs(b->stress), problem.curve->stress(b->spinodalLow) -
                                         problem.curve->stress(b->spinodalHigh)});
  N_VConst(1.0, uScale.get());
  N_VConst(1.0, fScale.get());

  void* kin = KINCreate(ctx);
  struct Guard {
    void* mem;
    ~Guard() { KINFree(&mem); }
  } guard{kin};
  const sunindextype nnz = 9 * static_cast<sunindextype>(n);  // 7 per g column, 2 N
  detail::Matrix jac(SUNSparseMatrix(n + 2, n + 2, nnz, CSC_MAT, ctx));
  detail::LinearSolver ls(SUNLinSol_KLU(x.get(), jac.get(), ctx));
  detail::check(KINInit(kin, fullResidual, x.get()), "KINInit");
  detail::check(KINSetUserData(kin, &d), "KINSetUserData");
  detail::check(KINSetLinearSolver(kin, ls.get(), jac.get()), "KINSetLinearSolver");
  detail::check(KINSetJacFn(kin, fullJacobian), "KINSetJacFn");
  detail::check(KINSetErrHandlerFn(kin, silent, nullptr), "KINSetErrHandlerFn");
  detail::check(KINSetFuncNormTol(kin, tolerance * stressScale), "KINSetFuncNormTol");
  detail::check(KINSetScaledStepTol(kin, 1e-15), "KINSetScaledStepTol");
  detail::check(KINSetMaxSetupCalls(kin, 1), "KINSetMaxSetupCalls");
  detail::check(KINSetNumMaxIters(kin, 200), "KINSetNumMaxIters");
  PeriodicResult r;
  r.flag = KINSol(kin, x.get(), KIN_LINESEARCH, uScale.get(), fScale.get());
  KINGetNumNonlinSolvIters(kin, &r.newtonIterations);
  detail::Vector f(N_VNew_Serial(n + 2, ctx));
  fullResidual(x.get(), f.get(), &d);
  const double* fv = N_VGetArrayPointer(f.get());
  double res = 0.0;
  for (int i = 0; i < n; ++i) res = std::max(res, std::abs(fv[i]) / stressScale);
  res = std::max({res, std::abs(fv[n]) / (d.border * n * deltaG),
                  std::abs(fv[n + 1]) / (d.border * n * deltaG)});
  r.residual = res;
  r.converged = res < 1e-8;
  r.selectedStress = xd[n];
  r.drift = xd[n + 1];
  r.g.assign(xd, xd + n);
  return r;
}

}  // namespace rheoband::continuum
