// Steady two-field state: KINSOL on the reflection-reduced half period (docs/continuum.md).
//
// Half period [0, H], H = L / (2 n), m cells of width h. The unknowns are the velocity
// fluctuation u and a density potential v at the interior nodes (u = v = 0 at both mirror
// planes), interleaved (u_1, v_1, u_2, v_2, ...); the cell values are
//   gdot_k = Gamma + (u_{k+1} - u_k) / h,   phi_k = phi_bar + (v_{k+1} - v_k) / h,
// so both means are exact. Ghost cells by reflection (gdot' = phi' = 0 at the walls). The cell
// stress and pressure use the fourth-order second difference,
//   s_k = sigma(gdot_k, phi_k) - kappa D2 gdot,   q_k = P(gdot_k, phi_k) - kappa_phi D2 phi,
// and the residuals are the differences of neighbouring cells, s_j - s_{j-1} and q_j - q_{j-1}:
// Sigma and Pi are their common values. Each residual reaches three nodes either side, so the
// Jacobian is a band of half-width 7 in the interleaved order; KINSOL forms it by difference
// quotients (15 residual evaluations per Jacobian).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <kinsol/kinsol.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include "continuum/number_text.hpp"
#include "continuum/profile_analysis.hpp"
#include "continuum/sundials_context.hpp"
#include "continuum/two_field.hpp"

namespace rheoband::continuum {

namespace {


// Value at the mirror wall of an even function sampled at h/2, 3h/2, 5h/2 (fourth order).
double wallValue(double v1, double v2, double v3) {
  return 1.171875 * v1 - 0.1953125 * v2 + 0.0234375 * v3;
}

double secondDifference(const double* e, double h) {
  return (16.0 * (e[1] + e[3]) - (e[0] + e[4]) - 30.0 * e[2]) / (12.0 * h * h);
}

struct HalfPeriodFields {
  const TwoFieldProblem* problem = nullptr;
  int m = 0;
  double h = 0.0;
  std::vector<double> gExt, pExt;  // cells -2 .. m+1
  std::vector<double> s, q;

  void fill(const double* x) {
    for (int k = 0; k < m; ++k) {
      const double u0 = k == 0 ? 0.0 : x[2 * (k - 1)];
      const double u1 = k == m - 1 ? 0.0 : x[2 * k];
      const double v0 = k == 0 ? 0.0 : x[2 * (k - 1) + 1];
      const double v1 = k == m - 1 ? 0.0 : x[2 * k + 1];
      gExt[k + 2] = problem->rate + (u1 - u0) / h;
      pExt[k + 2] = problem->phiMean + (v1 - v0) / h;
    }
    for (auto* e : {&gExt, &pExt}) {
      auto& v = *e;
      v[1] = v[2];
      v[0] = v[3];
      v[m + 2] = v[m + 1];
      v[m + 3] = v[m];
    }
    for (int k = 0; k < m; ++k) {
      SurfaceValue sv, pv;
      problem->surface->evaluate(gExt[k + 2], pExt[k + 2], sv, pv);
      s[k] = sv.value - problem->kappa * secondDifference(&gExt[k], h);
      q[k] = pv.value - problem->kappaPhi * secondDifference(&pExt[k], h);
    }
  }
};

int residualFn(N_Vector xv, N_Vector fv, void* data) {
  auto& hp = *static_cast<HalfPeriodFields*>(data);
  hp.fill(N_VGetArrayPointer(xv));
  double* f = N_VGetArrayPointer(fv);
  for (int j = 1; j < hp.m; ++j) {
    f[2 * (j - 1)] = hp.s[j] - hp.s[j - 1];
    f[2 * (j - 1) + 1] = hp.q[j] - hp.q[j - 1];
  }
  for (int i = 0; i < 2 * (hp.m - 1); ++i) {
    if (!std::isfinite(f[i])) return 1;  // recoverable: KINSOL shortens the step
  }
  return 0;
}

void silentErrors(int, const char*, const char*, char*, void*) {}

TwoFieldResult flatResult(const TwoFieldProblem& p, const TwoFieldSelection& sel,
                          const std::string& why) {
  TwoFieldResult r;
  r.converged = true;
  r.message = why;
  r.rate = p.rate;
  r.phiMean = p.phiMean;
  SurfaceValue sv, pv;
  p.surface->evaluate(p.rate, p.phiMean, sv, pv);
  r.selectedStress = sv.value;
  r.selectedPressure = pv.value;
  r.rateLow = r.rateHigh = p.rate;
  r.phiLow = r.phiHigh = p.phiMean;
  r.fractionHigh = sel.fractionHigh;
  r.construction = sel;
  r.y = {0.0, p.height};
  r.g = {p.rate, p.rate};
  r.phi = {p.phiMean, p.phiMean};
  return r;
}

}  // namespace

void validateTwoField(const TwoFieldProblem& p) {
  if (!p.surface) throw std::invalid_argument("continuum.flow_curve: the surface is missing");
  if (!(p.height > 0.0) || !std::isfinite(p.height)) {
    throw std::invalid_argument("scene key continuum.height = " + numberText(p.height) +
                                " is outside the allowed range (0, inf)");
  }
  if (!(p.kappa > 0.0) || !std::isfinite(p.kappa)) {
    throw std::invalid_argument("scene key continuum.kappa = " + numberText(p.kappa) +
                                " is outside the allowed range (0, inf)");
  }
  if (!(p.kappaPhi >= 0.0) || !std::isfinite(p.kappaPhi)) {
    throw std::invalid_argument("scene key continuum.kappa_phi = " + numberText(p.kappaPhi) +
                                " is outside the allowed range [0, inf)");
  }
  const auto [phiLo, phiHi] = p.surface->phiRange();
  if (!(p.phiMean >= phiLo && p.phiMean <= phiHi)) {
    throw std::invalid_argument("scene key continuum.phi = " + numberText(p.phiMean) +
                                " is outside the surface's phi range [" + numberText(phiLo) + ", " +
                                numberText(phiHi) + "]");
  }
  const double rateHi = p.surface->rateRange().second;
  if (!(p.rate >= 0.0 && p.rate <= rateHi)) {
    throw std::invalid_argument("scene key continuum.rate = " + numberText(p.rate) +
                                " is outside the surface's rate range [0, " + numberText(rateHi) + "]");
  }
}

TwoFieldResult solveTwoField(const TwoFieldProblem& p, const TwoFieldOptions& opt) {
  const auto start = std::chrono::steady_clock::now();
  validateTwoField(p);
  if (opt.bandPairs < 1) {
    throw std::invalid_argument("continuum.band_pairs = " + std::to_string(opt.bandPairs) +
                                " is outside the allowed range [1, inf)");
  }
  const TwoFieldSelection sel = selectConstantPressure(p.surface, p.rate, p.phiMean);
  auto finish = [&](TwoFieldResult r) {
    r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  };
  if (!sel.banded) return finish(flatResult(p, sel, sel.message));

  // Grid: the shorter of the decay lengths of the rate (sqrt(kappa / sigma_Pi')) and, with a
  // density gradient term, of the density (sqrt(kappa_phi / P_phi)) at both plateaus.
  const ConstantPressureCurve curve(p.surface, sel.pressure);
  double xi = std::numeric_limits<double>::infinity();
  for (const BandState* b : {&sel.slow, &sel.fast}) {
    xi = std::min(xi, std::sqrt(p.kappa / std::max(curve.slope(b->rate), 1e-300)));
    if (p.kappaPhi > 0.0) {
      xi = std::min(xi, std::sqrt(p.kappaPhi / std::max(b->pressure.dPhi, 1e-300)));
    }
  }
  const double w0 = 2.0 * xi;
  const double halfPeriod = p.height / (2.0 * opt.bandPairs);
  const int m = opt.cells > 0 ? opt.cells / (2 * opt.bandPairs)
                              : static_cast<int>(std::ceil(halfPeriod / w0 * opt.cellsPerWidth));
  if (m < 8) {
    throw std::invalid_argument("continuum.cells = " + std::to_string(opt.cells) +
                                " is too few: need at least 16 per band pair");
  }
  const double h = halfPeriod / m;

  TwoFieldResult r;
  r.rate = p.rate;
  r.phiMean = p.phiMean;
  r.construction = sel;
  r.cells = 2 * opt.bandPairs * m;
  r.halfSpacing = h;

  HalfPeriodFields hp;
  hp.problem = &p;
  hp.m = m;
  hp.h = h;
  hp.gExt.assign(m + 4, p.rate);
  hp.pExt.assign(m + 4, p.phiMean);
  hp.s.assign(m, 0.0);
  hp.q.assign(m, 0.0);

  // Guess: the plateaus of the selection joined by a tanh at the lever-rule interface (fast band
  // at the left wall), the density on the constant-pressure curve of the guessed rates.
  const double gl = sel.rateLow, gh = sel.rateHigh;
  const double y0 = sel.fractionHigh * halfPeriod;
  std::vector<double> g0(m), phi0(m);
  for (int k = 0; k < m; ++k) {
    const double y = (k + 0.5) * h;
    g0[k] = 0.5 * (gl + gh) + 0.5 * (gh - gl) * std::tanh((y0 - y) / w0);
    const double phi = curve.phiAt(g0[k]);
    phi0[k] = std::isfinite(phi) ? phi
                                 : sel.phiLow + (sel.phiHigh - sel.phiLow) * (g0[k] - gl) / (gh - gl);
  }
  detail::Context ctx;
  const sunindextype n = 2 * (m - 1);
  detail::Vector x(N_VNew_Serial(n, ctx));
  detail::Vector uScale(N_VNew_Serial(n, ctx));
  detail::Vector fScale(N_VNew_Serial(n, ctx));
  {
    double gm = 0.0, pm = 0.0;
    for (int k = 0; k < m; ++k) {
      gm += g0[k] / m;
      pm += phi0[k] / m;
    }
    double* xd = N_VGetArrayPointer(x.get());
    double u = 0.0, v = 0.0;
    for (int k = 0; k < m - 1; ++k) {
      u += h * (g0[k] - gm);
      v += h * (phi0[k] - pm);
      xd[2 * k] = u;
      xd[2 * k + 1] = v;
    }
  }
  const double deltaG = gh - gl;
  const double deltaPhi = std::max(std::abs(sel.phiHigh - sel.phiLow), 1e-6 * std::abs(p.phiMean) + 1e-12);
  const double stressScale = std::max(std::abs(sel.stress), 1e-300);
  const double pressureScale = std::max(std::abs(sel.pressure), 1e-300);
  {
    double* us = N_VGetArrayPointer(uScale.get());
    double* fs = N_VGetArrayPointer(fScale.get());
    for (int k = 0; k < m - 1; ++k) {
      us[2 * k] = 1.0 / (deltaG * h);
      us[2 * k + 1] = 1.0 / (deltaPhi * h);
      fs[2 * k] = 1.0 / stressScale;
      fs[2 * k + 1] = 1.0 / pressureScale;
    }
  }
  // Round-off floor: the cell values are differences of u and v over h, so an error eps |u| in u
  // is eps |u| / h in gdot and reaches the stress through sigma_g and kappa / h^2 (likewise v).
  const double eps = std::numeric_limits<double>::epsilon();
  const double errG = eps * (std::max(std::abs(gl), std::abs(gh)) + 0.25 * deltaG * halfPeriod / h);
  const double errPhi = eps * (std::abs(p.phiMean) + 0.25 * deltaPhi * halfPeriod / h);
  double sErr = 0.0, pErr = 0.0;
  for (const BandState* b : {&sel.slow, &sel.fast}) {
    sErr = std::max(sErr, std::abs(b->stress.dRate) * errG + std::abs(b->stress.dPhi) * errPhi +
                              6.0 * p.kappa * errG / (h * h) + eps * std::abs(sel.stress));
    pErr = std::max(pErr, std::abs(b->pressure.dRate) * errG + std::abs(b->pressure.dPhi) * errPhi +
                              6.0 * p.kappaPhi * errPhi / (h * h) + eps * std::abs(sel.pressure));
  }
  const double roundOff = 8.0 * std::max(sErr / stressScale, pErr / pressureScale);
  const double ftol = std::max(opt.tolerance, roundOff);
  const double stepTol = 16.0 * eps * m;

  void* kin = KINCreate(ctx);
  struct KinDeleter {
    void* mem;
    ~KinDeleter() { KINFree(&mem); }
  } kinGuard{kin};
  detail::Matrix jac(SUNBandMatrix(n, 7, 7, ctx));
  detail::LinearSolver ls(SUNLinSol_Band(x.get(), jac.get(), ctx));
  detail::check(KINInit(kin, residualFn, x.get()), "KINInit");
  detail::check(KINSetUserData(kin, &hp), "KINSetUserData");
  detail::check(KINSetLinearSolver(kin, ls.get(), jac.get()), "KINSetLinearSolver");
  detail::check(KINSetErrHandlerFn(kin, silentErrors, nullptr), "KINSetErrHandlerFn");
  detail::check(KINSetFuncNormTol(kin, opt.tolerance), "KINSetFuncNormTol");
  detail::check(KINSetScaledStepTol(kin, stepTol), "KINSetScaledStepTol");
  detail::check(KINSetMaxSetupCalls(kin, 1), "KINSetMaxSetupCalls");
  detail::check(KINSetNumMaxIters(kin, opt.maxIterations), "KINSetNumMaxIters");
  long iters = 0, fevals = 0;
  auto count = [&] {
    long it = 0, fe = 0;
    KINGetNumNonlinSolvIters(kin, &it);
    KINGetNumFuncEvals(kin, &fe);
    iters += it;
    fevals += fe;
  };
  int flag = KINSol(kin, x.get(), KIN_LINESEARCH, uScale.get(), fScale.get());
  count();
  if (flag == KIN_LINESEARCH_NONCONV || flag == KIN_STEP_LT_STPTOL) {
    // Stalled at the round-off floor: polish the smooth error with up to three full steps.
    KINSetNumMaxIters(kin, 3);
    KINSetScaledStepTol(kin, 0.0);
    const int f2 = KINSol(kin, x.get(), KIN_NONE, uScale.get(), fScale.get());
    count();
    if (f2 >= 0) flag = f2;
  }
  r.newtonIterations = iters;
  r.functionEvaluations = fevals;
  r.solverFlag = flag;

  hp.fill(N_VGetArrayPointer(x.get()));
  double maxF = 0.0;
  for (int j = 1; j < m; ++j) {
    maxF = std::max({maxF, std::abs(hp.s[j] - hp.s[j - 1]) / stressScale,
                     std::abs(hp.q[j] - hp.q[j - 1]) / pressureScale});
  }
  r.residual = maxF;
  r.converged = r.residual <= 10.0 * ftol;
  double sMean = 0.0, qMean = 0.0;
  for (int k = 0; k < m; ++k) {
    sMean += hp.s[k] / m;
    qMean += hp.q[k] / m;
  }
  r.selectedStress = sMean;
  r.selectedPressure = qMean;
  {
    const auto [sMin, sMax] = std::minmax_element(hp.s.begin(), hp.s.end());
    const auto [qMin, qMax] = std::minmax_element(hp.q.begin(), hp.q.end());
    r.stressSpread = *sMax - *sMin;
    r.pressureSpread = *qMax - *qMin;
  }
  r.halfRates.assign(hp.gExt.begin() + 2, hp.gExt.begin() + 2 + m);
  r.halfPhi.assign(hp.pExt.begin() + 2, hp.pExt.begin() + 2 + m);

  const HalfProfile a = analyzeHalfPeriod(r.halfRates, h);
  const auto& ph = r.halfPhi;
  const double phiLeft = wallValue(ph[0], ph[1], ph[2]);
  const double phiRight = wallValue(ph[m - 1], ph[m - 2], ph[m - 3]);
  r.rateLow = a.rateLow;
  r.rateHigh = a.rateHigh;
  r.phiHigh = a.fastLeft ? phiLeft : phiRight;
  r.phiLow = a.fastLeft ? phiRight : phiLeft;
  r.interfaceWidth = a.width;
  r.banded = r.converged && a.amplitude > 1e-6 * deltaG;
  r.fractionHigh = a.fastLeft ? a.interface / halfPeriod : 1.0 - a.interface / halfPeriod;
  r.cellsPerWidth = (r.banded ? a.width : w0) / h;
  if (!r.converged) {
    r.message = "Newton (KINSOL flag " + std::to_string(flag) + ") did not converge: residual " +
                numberText(r.residual) + " after " + std::to_string(iters) + " iterations";
  } else if (!r.banded) {
    r.message = "no banding: Newton converged to the homogeneous state (box too small for an "
                "interface pair)";
  } else {
    r.message = "banded";
  }
  if (r.cellsPerWidth < 4.0) {
    r.warnings.push_back("the interface is only " + numberText(r.cellsPerWidth) +
                         " cells wide (w/h < 4): the answer is grid dependent; refine "
                         "continuum.cells");
  }
  if (!r.banded) {
    TwoFieldResult flat = flatResult(p, sel, r.message);
    flat.converged = r.converged;
    flat.residual = r.residual;
    flat.cells = r.cells;
    flat.newtonIterations = r.newtonIterations;
    flat.functionEvaluations = r.functionEvaluations;
    flat.solverFlag = r.solverFlag;
    flat.warnings = r.warnings;
    return finish(std::move(flat));
  }
  // Unfold to the full period: mirror, then repeat.
  const int full = 2 * opt.bandPairs * m;
  r.y.resize(full);
  r.g.resize(full);
  r.phi.resize(full);
  for (int j = 0; j < full; ++j) {
    const int qd = j % (2 * m);
    const double offset = (j / (2 * m)) * 2.0 * halfPeriod;
    const int k = qd < m ? m - 1 - qd : qd - m;
    r.y[j] = offset + (qd < m ? halfPeriod - (k + 0.5) * h : halfPeriod + (k + 0.5) * h);
    r.g[j] = r.halfRates[k];
    r.phi[j] = r.halfPhi[k];
  }
  for (int pair = 0; pair < opt.bandPairs; ++pair) {
    r.interfaces.push_back(pair * 2.0 * halfPeriod + halfPeriod - a.interface);
    r.interfaces.push_back(pair * 2.0 * halfPeriod + halfPeriod + a.interface);
  }
  return finish(std::move(r));
}

}  // namespace rheoband::continuum
