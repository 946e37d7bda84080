#include "continuum/transient.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <random>
#include <stdexcept>

#include <cvode/cvode.h>
#include <ida/ida.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "continuum/fast_nvector.hpp"
#include "continuum/stencil.hpp"
#include "continuum/sundials_context.hpp"
#include "continuum/transient_output.hpp"

namespace rheoband::continuum {

namespace {

using Clock = std::chrono::steady_clock;

struct Periodic {
  const StressStencil* stencil = nullptr;
  int n = 0;
  std::vector<double> gExt;  // g_{-2} .. g_{N+1}
  std::vector<double> s;
  void wrap() {
    gExt[0] = gExt[n];
    gExt[1] = gExt[n + 1];
    gExt[n + 2] = gExt[2];
    gExt[n + 3] = gExt[3];
  }
  void fillStresses() {
    for (int i = 0; i < n; ++i) s[i] = stencil->stress(&gExt[i]);
  }
  double meanStress() const {
    double m = 0.0;
    for (double v : s) m += v;
    return m / n;
  }
  double residual(double sigma, double scale) const {
    double r = 0.0;
    for (double v : s) r = std::max(r, std::abs(v - sigma));
    return r / scale;
  }
};

void checkCells(const std::vector<double>& g0) {
  if (g0.size() < 8) {
    throw std::invalid_argument("a transient needs at least 8 cells, got " +
                                std::to_string(g0.size()));
  }
}

// ---------------------------------------------------------------- IDA: constrained relaxation

struct RelaxData {
  Periodic per;
  double tau = 1.0;
  std::optional<double> imposed;
  long jacobians = 0;
  std::vector<std::array<double, 5>> rows;
};

int relaxResidual(sunrealtype, N_Vector yy, N_Vector yp, N_Vector rr, void* data) {
  auto& d = *static_cast<RelaxData*>(data);
  const int n = d.per.n;
  const double* y = N_VGetArrayPointer(yy);
  const double* dy = N_VGetArrayPointer(yp);
  double* r = N_VGetArrayPointer(rr);
  std::copy(y, y + n, d.per.gExt.begin() + 2);
  d.per.wrap();
  d.per.fillStresses();
  const double sigma = y[n];
  for (int i = 0; i < n; ++i) r[i] = d.tau * dy[i] + d.per.s[i] - sigma;
  r[n] = d.imposed ? sigma - *d.imposed : sigma - d.per.meanStress();
  for (int i = 0; i <= n; ++i) {
    if (!std::isfinite(r[i])) return 1;
  }
  return 0;
}

int relaxJacobian(sunrealtype, sunrealtype cj, N_Vector yy, N_Vector, N_Vector, SUNMatrix jac,
                  void* data, N_Vector, N_Vector, N_Vector) {
  auto& d = *static_cast<RelaxData*>(data);
  ++d.jacobians;
  const int n = d.per.n;
  const double* y = N_VGetArrayPointer(yy);
  std::copy(y, y + n, d.per.gExt.begin() + 2);
  d.per.wrap();
  for (int i = 0; i < n; ++i) d.rows[i] = d.per.stencil->jacobian(&d.per.gExt[i]);
  sunindextype* colptr = SUNSparseMatrix_IndexPointers(jac);
  sunindextype* rowval = SUNSparseMatrix_IndexValues(jac);
  double* val = SUNSparseMatrix_Data(jac);
  sunindextype nz = 0;
  for (int j = 0; j < n; ++j) {
    colptr[j] = nz;
    // Rows i = j - o (periodic) hold d s_i / d g_j = rows[i][o + 2]; sorted by row.
    std::array<std::pair<int, double>, 5> entries;
    double colSum = 0.0;
    for (int o = -2; o <= 2; ++o) {
      const int i = ((j - o) % n + n) % n;
      const double v = d.rows[i][o + 2];
      entries[o + 2] = {i, v + (i == j ? cj * d.tau : 0.0)};
      colSum += v;
    }
    std::sort(entries.begin(), entries.end());
    for (const auto& [i, v] : entries) {
      rowval[nz] = i;
      val[nz++] = v;
    }
    rowval[nz] = n;
    val[nz++] = d.imposed ? 0.0 : -colSum / n;
  }
  colptr[n] = nz;
  for (int i = 0; i < n; ++i) {
    rowval[nz] = i;
    val[nz++] = -1.0;
  }
  rowval[nz] = n;
  val[nz++] = 1.0;
  colptr[n + 1] = nz;
  return 0;
}

void silentIda(int, const char*, const char*, char*, void*) {}

}  // namespace

std::vector<double> seededPerturbation(int cells, std::uint64_t seed, int modes) {
  std::mt19937_64 rng(seed);
  auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  std::vector<double> p(cells, 0.0);
  for (int k = 1; k <= modes; ++k) {
    const double amp = uniform() / k;
    const double phase = 2.0 * std::numbers::pi * uniform();
    for (int i = 0; i < cells; ++i) {
      p[i] += amp * std::cos(2.0 * std::numbers::pi * k * (i + 0.5) / cells + phase);
    }
  }
  double mean = 0.0;
  for (double v : p) mean += v / cells;
  double mx = 0.0;
  for (double& v : p) {
    v -= mean;
    mx = std::max(mx, std::abs(v));
  }
  for (double& v : p) v /= mx;
  return p;
}

std::vector<double> crossings(const std::vector<double>& g, double height, double level) {
  const int n = static_cast<int>(g.size());
  const double h = height / n;
  auto at = [&](int k) { return g[((k % n) + n) % n]; };
  std::vector<double> out;
  for (int k = 0; k < n; ++k) {
    const double a = at(k) - level, b = at(k + 1) - level;
    if ((a > 0.0) == (b > 0.0) || a == b) continue;
    const double v[4] = {at(k - 1), at(k), at(k + 1), at(k + 2)};
    auto p = [&](double t) {
      const double tm1 = t + 1.0, t1 = t - 1.0, t2 = t - 2.0;
      return -v[0] * t * t1 * t2 / 6.0 + v[1] * tm1 * t1 * t2 / 2.0 - v[2] * tm1 * t * t2 / 2.0 +
             v[3] * tm1 * t * t1 / 6.0 - level;
    };
    double lo = 0.0, hi = 1.0;
    const double plo = p(lo);
    for (int it = 0; it < 60; ++it) {
      const double c = 0.5 * (lo + hi);
      if ((p(c) > 0.0) == (plo > 0.0)) lo = c; else hi = c;
    }
    out.push_back((k + 0.5 + 0.5 * (lo + hi)) * h);
  }
  return out;
}

TransientResult relaxConstrained(const SteadyProblem& problem, std::vector<double> g0,
                                 const TransientOptions& o) {
  const auto start = Clock::now();
  checkCells(g0);
  SteadyProblem p = problem;
  double mean0 = 0.0;
  for (double v : g0) mean0 += v / static_cast<double>(g0.size());
  p.rate = mean0;
  validateProblem(p);
  const int n = static_cast<int>(g0.size());
  const double h = p.height / n;
  StressStencil stencil(*p.curve, p.gradient, h);
  RelaxData d;
  d.per = Periodic{&stencil, n, std::vector<double>(n + 4), std::vector<double>(n)};
  d.tau = o.timeScale;
  d.imposed = o.imposedStress;
  d.rows.resize(n);
  const double sScale = transientStressScale(p, g0);
  const double gScale = transientRateScale(g0);

  detail::Context ctx;
  detail::Vector yy(N_VNew_Serial(n + 1, ctx)), yp(N_VNew_Serial(n + 1, ctx));
  detail::Vector id(N_VNew_Serial(n + 1, ctx)), atol(N_VNew_Serial(n + 1, ctx));
  double* y = N_VGetArrayPointer(yy.get());
  double* dy = N_VGetArrayPointer(yp.get());
  std::copy(g0.begin(), g0.end(), y);
  std::copy(g0.begin(), g0.end(), d.per.gExt.begin() + 2);
  d.per.wrap();
  d.per.fillStresses();
  // Consistent initial values: Sigma from its own equation, g' from the differential ones.
  y[n] = o.imposedStress ? *o.imposedStress : d.per.meanStress();
  for (int i = 0; i < n; ++i) dy[i] = (y[n] - d.per.s[i]) / d.tau;
  dy[n] = 0.0;
  double* idv = N_VGetArrayPointer(id.get());
  double* av = N_VGetArrayPointer(atol.get());
  for (int i = 0; i < n; ++i) {
    idv[i] = 1.0;
    av[i] = o.absoluteTolerance * gScale;
  }
  idv[n] = 0.0;
  av[n] = o.absoluteTolerance * sScale;

  void* ida = IDACreate(ctx);
  struct IdaGuard {
    void* mem;
    ~IdaGuard() { IDAFree(&mem); }
  } guard{ida};
  const sunindextype nnz = 6 * static_cast<sunindextype>(n) + n + 1;
  detail::Matrix jac(SUNSparseMatrix(n + 1, n + 1, nnz, CSC_MAT, ctx));
  detail::LinearSolver ls(SUNLinSol_KLU(yy.get(), jac.get(), ctx));
  detail::check(IDAInit(ida, relaxResidual, 0.0, yy.get(), yp.get()), "IDAInit");
  detail::check(IDASVtolerances(ida, o.relativeTolerance, atol.get()), "IDASVtolerances");
  detail::check(IDASetUserData(ida, &d), "IDASetUserData");
  detail::check(IDASetId(ida, id.get()), "IDASetId");
  detail::check(IDASetLinearSolver(ida, ls.get(), jac.get()), "IDASetLinearSolver");
  detail::check(IDASetJacFn(ida, relaxJacobian), "IDASetJacFn");
  detail::check(IDASetMaxNumSteps(ida, o.maxSteps), "IDASetMaxNumSteps");
  detail::check(IDASetErrHandlerFn(ida, silentIda, nullptr), "IDASetErrHandlerFn");

  TransientResult r;
  auto record = [&](double t) {
    std::copy(y, y + n, d.per.gExt.begin() + 2);
    d.per.wrap();
    d.per.fillStresses();
    double mean = 0.0;
    for (int i = 0; i < n; ++i) mean += y[i] / n;
    r.times.push_back(t);
    r.stress.push_back(y[n]);
    r.meanRate.push_back(mean);
    r.residual.push_back(d.per.residual(y[n], sScale));
    if (o.keepSnapshots) r.snapshots.emplace_back(y, y + n);
  };
  advanceThroughOutputs(
      o, "IDA",
      [&](double tout, double& t) { return IDASolve(ida, tout, &t, yy.get(), yp.get(), IDA_NORMAL); },
      record, r);
  long steps = 0, fe = 0;
  IDAGetNumSteps(ida, &steps);
  IDAGetNumResEvals(ida, &fe);
  r.steps = steps;
  r.residualEvaluations = fe;
  r.jacobianEvaluations = d.jacobians;
  r.g.assign(y, y + n);
  r.y.resize(n);
  for (int i = 0; i < n; ++i) r.y[i] = (i + 0.5) * h;
  r.wallSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

// ---------------------------------------------------------------- CVODE: momentum form

namespace {

struct MomentumData {
  Periodic per;
  double rho = 1.0;
  double rate = 0.0;
  double h = 0.0;
  long jacobians = 0;
  std::vector<std::array<double, 7>> rows;
  void fillRates(const double* u) {
    const int n = per.n;
    for (int i = 0; i < n; ++i) {
      const double next = i + 1 < n ? u[i + 1] : u[0];
      per.gExt[i + 2] = rate + (next - u[i]) / h;
    }
    per.wrap();
  }
};

int momentumRhs(sunrealtype, N_Vector uv, N_Vector fv, void* data) {
  auto& d = *static_cast<MomentumData*>(data);
  const int n = d.per.n;
  d.fillRates(N_VGetArrayPointer(uv));
  d.per.fillStresses();
  double* f = N_VGetArrayPointer(fv);
  for (int i = 0; i < n; ++i) {
    const double prev = i > 0 ? d.per.s[i - 1] : d.per.s[n - 1];
    f[i] = (d.per.s[i] - prev) / (d.h * d.rho);
    if (!std::isfinite(f[i])) return 1;
  }
  return 0;
}

// d f_i / d u_j: periodic band of half-width 3, as CSC for KLU.
int momentumJacobian(sunrealtype, N_Vector uv, N_Vector, SUNMatrix jac, void* data, N_Vector,
                     N_Vector, N_Vector) {
  auto& d = *static_cast<MomentumData*>(data);
  const int n = d.per.n;
  d.fillRates(N_VGetArrayPointer(uv));
  ++d.jacobians;
  auto& rows = d.rows;  // rows[i][j - i + 3]
  for (auto& r : rows) r.fill(0.0);
  std::vector<std::array<double, 5>> ds(n);
  for (int c = 0; c < n; ++c) ds[c] = d.per.stencil->jacobian(&d.per.gExt[c]);
  const double scale = 1.0 / (d.h * d.rho);
  for (int i = 0; i < n; ++i) {
    for (int side = 0; side < 2; ++side) {
      const int c = i - side;  // s_i (+) and s_{i-1} (-)
      const double sign = side == 0 ? scale : -scale;
      const int cw = (c + n) % n;
      for (int o = -2; o <= 2; ++o) {
        const int q = c + o;  // unwrapped cell; g_q = rate + (u_{q+1} - u_q)/h
        const double coef = sign * ds[cw][o + 2] / d.h;
        rows[i][q - i + 3] -= coef;
        rows[i][q + 1 - i + 3] += coef;
      }
    }
  }
  sunindextype* colptr = SUNSparseMatrix_IndexPointers(jac);
  sunindextype* rowval = SUNSparseMatrix_IndexValues(jac);
  double* val = SUNSparseMatrix_Data(jac);
  sunindextype nz = 0;
  for (int j = 0; j < n; ++j) {
    colptr[j] = nz;
    std::array<std::pair<int, double>, 7> entries;
    for (int off = -3; off <= 3; ++off) {
      const int i = ((j - off) % n + n) % n;
      entries[off + 3] = {i, rows[i][off + 3]};
    }
    std::sort(entries.begin(), entries.end());
    for (const auto& [i, v] : entries) {
      rowval[nz] = i;
      val[nz++] = v;
    }
  }
  colptr[n] = nz;
  return 0;
}

void silentCvode(int, const char*, const char*, char*, void*) {}

}  // namespace

TransientResult integrateMomentum(const SteadyProblem& problem, std::vector<double> g0,
                                  const TransientOptions& o) {
  const auto start = Clock::now();
  checkCells(g0);
  SteadyProblem p = problem;
  const int n = static_cast<int>(g0.size());
  double mean0 = 0.0;
  for (double v : g0) mean0 += v / n;
  p.rate = mean0;
  validateProblem(p);
  const double h = p.height / n;
  StressStencil stencil(*p.curve, p.gradient, h);
  MomentumData d;
  d.per = Periodic{&stencil, n, std::vector<double>(n + 4), std::vector<double>(n)};
  d.rho = o.timeScale;
  d.rate = mean0;
  d.h = h;
  const double sScale = transientStressScale(p, g0);
  const double gScale = transientRateScale(g0);

  detail::Context ctx;
  detail::Vector u(detail::newFastSerial(n, ctx));
  double* uv = N_VGetArrayPointer(u.get());
  // u_{i+1} - u_i = h (g_i - Gamma), u_0 = 0.
  uv[0] = 0.0;
  for (int i = 0; i + 1 < n; ++i) uv[i + 1] = uv[i] + h * (g0[i] - mean0);

  void* cv = CVodeCreate(CV_BDF, ctx);
  struct CvGuard {
    void* mem;
    ~CvGuard() { CVodeFree(&mem); }
  } guard{cv};
  d.rows.resize(n);
  detail::Matrix jac(SUNSparseMatrix(n, n, 7 * static_cast<sunindextype>(n), CSC_MAT, ctx));
  detail::LinearSolver ls(SUNLinSol_KLU(u.get(), jac.get(), ctx));
  detail::check(CVodeInit(cv, momentumRhs, 0.0, u.get()), "CVodeInit");
  // u ~ Gamma h per cell of rate deviation, summed: scale the absolute tolerance by gScale L.
  detail::check(CVodeSStolerances(cv, o.relativeTolerance, o.absoluteTolerance * gScale * p.height),
                "CVodeSStolerances");
  detail::check(CVodeSetUserData(cv, &d), "CVodeSetUserData");
  detail::check(CVodeSetLinearSolver(cv, ls.get(), jac.get()), "CVodeSetLinearSolver");
  detail::check(CVodeSetJacFn(cv, momentumJacobian), "CVodeSetJacFn");
  detail::check(CVodeSetMaxNumSteps(cv, o.maxSteps), "CVodeSetMaxNumSteps");
  detail::check(CVodeSetErrHandlerFn(cv, silentCvode, nullptr), "CVodeSetErrHandlerFn");

  TransientResult r;
  auto record = [&](double t) {
    d.fillRates(uv);
    d.per.fillStresses();
    std::vector<double> g(d.per.gExt.begin() + 2, d.per.gExt.begin() + 2 + n);
    double mean = 0.0;
    for (double v : g) mean += v / n;
    const double sm = d.per.meanStress();
    r.times.push_back(t);
    r.stress.push_back(sm);
    r.meanRate.push_back(mean);
    r.residual.push_back(d.per.residual(sm, sScale));
    if (o.keepSnapshots) r.snapshots.push_back(g);
    r.g = std::move(g);
  };
  advanceThroughOutputs(
      o, "CVODE", [&](double tout, double& t) { return CVode(cv, tout, u.get(), &t, CV_NORMAL); },
      record, r);
  long steps = 0, fe = 0, pe = 0;
  CVodeGetNumSteps(cv, &steps);
  CVodeGetNumRhsEvals(cv, &fe);
  pe = d.jacobians;
  r.steps = steps;
  r.residualEvaluations = fe;
  r.jacobianEvaluations = pe;
  r.y.resize(n);
  for (int i = 0; i < n; ++i) r.y[i] = (i + 0.5) * h;
  r.wallSeconds = std::chrono::duration<double>(Clock::now() - start).count();
  return r;
}

double frontVelocity(const SteadyProblem& problem, double imposedStress, double duration,
                     const SteadyOptions& grid) {
  SteadyOptions so = grid;
  so.bandPairs = 1;
  const SteadyResult steady = solveSteady(problem, so);
  if (!steady.banded) {
    throw std::invalid_argument("frontVelocity needs a banded steady state: " + steady.message);
  }
  TransientOptions o;
  o.endTime = duration;
  o.outputTimes = {0.5 * duration, duration};
  o.imposedStress = imposedStress;
  o.relativeTolerance = 1e-10;
  o.absoluteTolerance = 1e-12;
  const TransientResult tr = relaxConstrained(problem, steady.g, o);
  if (tr.times.size() < 3) throw std::runtime_error("front velocity run failed: " + tr.message);
  // The fast band is centred at L/2: its upper edge is the larger crossing.
  const double level = 0.5 * (steady.rateLow + steady.rateHigh);
  auto upper = [&](const std::vector<double>& g) {
    const auto c = crossings(g, problem.height, level);
    if (c.size() != 2) throw std::runtime_error("front velocity: the band pair did not survive");
    return std::max(c[0], c[1]);
  };
  // Between the two outputs the front has left its initial transient.
  return (upper(tr.snapshots[2]) - upper(tr.snapshots[1])) / (tr.times[2] - tr.times[1]);
}

}  // namespace rheoband::continuum
