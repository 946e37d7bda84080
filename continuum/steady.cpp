#include "continuum/number_text.hpp"
#include "continuum/steady.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <kinsol/kinsol.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

#include "continuum/profile_analysis.hpp"
#include "continuum/stencil.hpp"
#include "continuum/sundials_context.hpp"
#include "continuum/transient.hpp"

namespace rheoband::continuum {

namespace {


// The reduced problem: unknowns x = (u_1 .. u_{M-1}), u_0 = u_M = 0.
struct HalfPeriod {
  const StressStencil* stencil = nullptr;
  int m = 0;
  double h = 0.0;
  double rate = 0.0;
  std::vector<double> gExt;  // g_{-2} .. g_{M+1}
  std::vector<double> s;
  // Grid metric at the cells (mapped grid y = Y(xi), uniform in xi): J = dy/dxi, and the
  // factors of StressStencil: a = 1/J^2, b = -Y''/J^3, e = 1/J. Uniform grid: 1, 1, 0, 1.
  std::vector<double> jac, ma, mb, me;
  long jacobians = 0;

  int reflect(int c) const { return c < 0 ? -c - 1 : (c >= m ? 2 * m - 1 - c : c); }
  void fillRates(const double* x) {
    for (int k = 0; k < m; ++k) {
      const double uk = k == 0 ? 0.0 : x[k - 1];
      const double uk1 = k == m - 1 ? 0.0 : x[k];
      gExt[k + 2] = rate + (uk1 - uk) / (h * jac[k]);
    }
    gExt[1] = gExt[2];
    gExt[0] = gExt[3];
    gExt[m + 2] = gExt[m + 1];
    gExt[m + 3] = gExt[m];
  }
  void fillStresses() {
    for (int k = 0; k < m; ++k) s[k] = stencil->stress(&gExt[k], ma[k], mb[k], me[k]);
  }
};

int residualFn(N_Vector xv, N_Vector fv, void* data) {
  auto& hp = *static_cast<HalfPeriod*>(data);
  const double* x = N_VGetArrayPointer(xv);
  double* f = N_VGetArrayPointer(fv);
  hp.fillRates(x);
  hp.fillStresses();
  for (int j = 0; j < hp.m - 1; ++j) f[j] = hp.s[j + 1] - hp.s[j];
  for (int j = 0; j < hp.m - 1; ++j) {
    if (!std::isfinite(f[j])) return 1;  // recoverable: KINSOL shortens the step
  }
  return 0;
}

int jacobianFn(N_Vector xv, N_Vector /*fv*/, SUNMatrix jac, void* data, N_Vector, N_Vector) {
  auto& hp = *static_cast<HalfPeriod*>(data);
  ++hp.jacobians;
  hp.fillRates(N_VGetArrayPointer(xv));
  // kinLsSetup has zeroed the matrix.
  const int n = hp.m - 1;
  for (int j = 0; j < n; ++j) {
    for (int side = 0; side < 2; ++side) {
      const int k = j + 1 - side;
      const double sign = side == 0 ? 1.0 : -1.0;
      const auto d = hp.stencil->jacobian(&hp.gExt[k], hp.ma[k], hp.mb[k], hp.me[k]);
      for (int o = -2; o <= 2; ++o) {
        const int c = hp.reflect(k + o);
        const double coef = sign * d[o + 2] / (hp.h * hp.jac[c]);
        // g_c = rate + (u_{c+1} - u_c)/h; x index of u_i is i - 1.
        if (c + 1 <= n) SM_ELEMENT_B(jac, j, c) += coef;
        if (c >= 1) SM_ELEMENT_B(jac, j, c - 1) -= coef;
      }
    }
  }
  return 0;
}

void silentErrors(int, const char*, const char*, char*, void*) {}

SteadyResult homogeneous(const SteadyProblem& p, const std::string& why) {
  SteadyResult r;
  r.banded = false;
  r.converged = true;
  r.message = why;
  r.rate = p.rate;
  r.selectedStress = p.curve->stress(p.rate);
  r.rateLow = r.rateHigh = p.rate;
  r.y = {0.0, p.height};  // the flat profile, by its two ends
  r.g = {p.rate, p.rate};
  return r;
}

double widthGuess(const SteadyProblem& p, const Binodal& b) {
  const auto xi = [&](double g) {
    return std::sqrt(p.gradient.kappa(g) / std::max(p.curve->slope(g), 1e-300));
  };
  // Twice the shorter decay length: the tanh width for the cubic, and the scale the grid must
  // resolve when one branch is much stiffer (a regularized solid band).
  return 2.0 * std::min(xi(b.rateLow), xi(b.rateHigh));
}

// Band analysis on the (possibly mapped) half-period grid of a result.
HalfProfile analyzeHalfPeriodMapped(const SteadyResult& res) {
  const auto& g = res.halfRates;
  const double h = res.halfSpacing;
  HalfProfile a = analyzeHalfPeriod(g, h);  // in xi
  const auto& jac = res.halfJacobian;
  if (std::all_of(jac.begin(), jac.end(), [](double j) { return j == 1.0; })) return a;
  const int m = static_cast<int>(g.size());
  if (!(a.amplitude > 0.0)) return a;
  // Interface: y(xi) by cubic interpolation of the cell positions in xi.
  {
    const double t = a.interface / h - 0.5;
    const int k = std::clamp(static_cast<int>(std::floor(t)), 1, m - 3);
    const double u = t - k;
    const double* v = &res.halfY[k - 1];
    const double um1 = u + 1.0, u1 = u - 1.0, u2 = u - 2.0;
    a.interface = -v[0] * u * u1 * u2 / 6.0 + v[1] * um1 * u1 * u2 / 2.0 -
                  v[2] * um1 * u * u2 / 2.0 + v[3] * um1 * u * u1 / 6.0;
  }
  double integral = 0.0, slope = 0.0;
  auto at = [&](int k) { return g[k < 0 ? -k - 1 : (k >= m ? 2 * m - 1 - k : k)]; };
  for (int k = 0; k < m; ++k) {
    const double x = (2.0 * g[k] - a.rateHigh - a.rateLow) / a.amplitude;
    integral += h * jac[k] * (1.0 - x * x);
    const double d1 = (8.0 * (at(k + 1) - at(k - 1)) - (at(k + 2) - at(k - 2))) / (12.0 * h);
    slope = std::max(slope, std::abs(d1) / jac[k]);
  }
  a.width = 0.5 * integral;
  a.slopeWidth = a.amplitude / (2.0 * slope);
  return a;
}

// Grid density rho(y) = dxi/dy = 1 + B sum sech^2((y - y_i)/l) with the interface y0 and its
// mirror images about both walls (so rho is even about each wall, as the reflection needs).
struct Mapping {
  double height, y0, ell, strength;
  std::array<double, 3> images() const { return {y0, -y0, 2.0 * height - y0}; }
  // Terms further than 40 l from an image are below 1e-34 of the peak: skipped.
  static bool far(double z) { return std::abs(z) > 40.0; }
  double rho(double y) const {
    double r = 1.0;
    for (double yi : images()) {
      const double z = (y - yi) / ell;
      if (far(z)) continue;
      const double c = 1.0 / std::cosh(z);
      r += strength * c * c;
    }
    return r;
  }
  double rhoPrime(double y) const {
    double r = 0.0;
    for (double yi : images()) {
      const double z = (y - yi) / ell;
      if (far(z)) continue;
      const double t = std::tanh(z);
      r -= 2.0 * strength * (1.0 - t * t) * t / ell;
    }
    return r;
  }
  double xi(double y) const {
    double x = y;
    for (double yi : images()) {
      const double z = (y - yi) / ell, z0 = yi / ell;
      x += strength * ell *
           ((far(z) ? (z > 0 ? 1.0 : -1.0) : std::tanh(z)) + (far(z0) ? (z0 > 0 ? 1.0 : -1.0) : std::tanh(z0)));
    }
    return x;
  }
  // y with xi(y) = target, by safeguarded Newton from `start` (the previous cell when marching).
  double inverse(double target, double start) const {
    double lo = 0.0, hi = height;
    double y = std::clamp(start, 0.0, height);
    for (int it = 0; it < 200; ++it) {
      const double f = xi(y) - target;
      if (f == 0.0) return y;
      if (f > 0.0) hi = y; else lo = y;
      double next = y - f / rho(y);
      if (!(next >= lo && next <= hi)) next = 0.5 * (lo + hi);
      if (std::abs(next - y) < 1e-14 * height) return next;
      y = next;
    }
    return y;
  }
};

}  // namespace

void validateProblem(const SteadyProblem& p) {
  if (!p.curve) throw std::invalid_argument("continuum.flow_curve is missing");
  if (!(p.height > 0.0) || !std::isfinite(p.height)) {
    throw std::invalid_argument("scene key continuum.height = " + numberText(p.height) +
                                " is outside the allowed range (0, inf)");
  }
  if (!(p.gradient.kappa0 > 0.0) || !std::isfinite(p.gradient.kappa0)) {
    throw std::invalid_argument("scene key continuum.kappa = " + numberText(p.gradient.kappa0) +
                                " is outside the allowed range (0, inf)");
  }
  const auto [lo, hi] = p.curve->validRange();
  if (!(p.rate >= lo && p.rate <= hi)) {
    throw std::invalid_argument("scene key continuum.rate = " + numberText(p.rate) +
                                " is outside the flow curve's data range [" + numberText(lo) + ", " +
                                numberText(hi) + "]");
  }
  if (!(p.gradient.kappa(p.rate) > 0.0)) {
    throw std::invalid_argument("scene key continuum.kappa_slope = " + numberText(p.gradient.kappaSlope) +
                                " makes kappa(g) <= 0 at g = " + numberText(p.rate) +
                                "; kappa(g) = kappa (1 + kappa_slope g) must stay positive");
  }
}

SteadyResult solveSteady(const SteadyProblem& p, const SteadyOptions& opt,
                         const SteadyResult* previous) {
  const auto start = std::chrono::steady_clock::now();
  validateProblem(p);
  if (opt.bandPairs < 1) {
    throw std::invalid_argument("continuum.band_pairs = " + std::to_string(opt.bandPairs) +
                                " is outside the allowed range [1, inf)");
  }
  const auto binodal = equalAreaPair(*p.curve, p.gradient, p.rate);
  if (!binodal) {
    return homogeneous(p, "no banding: the flow curve has no equal-area pair (monotonic in the "
                          "scanned range); the flow is homogeneous");
  }
  for (double g : {binodal->rateLow, binodal->rateHigh}) {
    if (!(p.gradient.kappa(g) > 0.0)) {
      throw std::invalid_argument("scene key continuum.kappa_slope = " +
                                  numberText(p.gradient.kappaSlope) + " makes kappa(g) <= 0 at g = " +
                                  numberText(g) + " inside the banding range");
    }
  }
  if (!(p.rate > binodal->rateLow && p.rate < binodal->rateHigh)) {
    auto r = homogeneous(p, "no banding: the rate " + numberText(p.rate) +
                                " is outside the binodal (" + numberText(binodal->rateLow) + ", " +
                                numberText(binodal->rateHigh) + "); the flow is homogeneous");
    r.construction = binodal;
    r.fractionHigh = r.fractionHighLever = p.rate >= binodal->rateHigh ? 1.0 : 0.0;
    return r;
  }

  std::vector<std::string> rangeWarnings;
  {
    const auto [lo, hi] = p.curve->validRange();
    for (double g : {binodal->rateLow, binodal->rateHigh}) {
      if (g < lo || g > hi) {
        rangeWarnings.push_back("the plateau rate " + numberText(g) +
                                " lies outside the flow curve's data range [" + numberText(lo) + ", " +
                                numberText(hi) + "]: the prediction extrapolates the fit");
      }
    }
  }
  const double halfPeriod = p.height / (2.0 * opt.bandPairs);
  const double w0 = widthGuess(p, *binodal);
  const double gl = binodal->rateLow, gh = binodal->rateHigh;
  // The interface of the guess: lever rule, or the previous state's moved by it.
  const double leverY0 = (p.rate - gl) / (gh - gl) * halfPeriod;
  double y0 = leverY0;
  double shift = 0.0;
  if (previous && previous->banded && previous->halfY.size() >= 4) {
    const HalfProfile a = analyzeHalfPeriodMapped(*previous);
    shift = (p.rate - previous->rate) / (previous->rateHigh - previous->rateLow) * halfPeriod;
    y0 = std::clamp(a.interface + (a.fastLeft ? shift : -shift), 0.0, halfPeriod);
  } else {
    previous = nullptr;
  }
  const bool mapped = opt.clustering > 0.0;
  const Mapping map{halfPeriod, y0, opt.clusterWidth * w0, opt.clustering};
  const double xiTotal = mapped ? map.xi(halfPeriod) : halfPeriod;
  const double finest = mapped ? 1.0 / (1.0 + opt.clustering) : 1.0;  // min dy/dxi, about
  int m = opt.cells > 0 ? opt.cells / (2 * opt.bandPairs)
                        : static_cast<int>(std::ceil(xiTotal * finest / w0 * opt.cellsPerWidth));
  if (m < 8) {
    throw std::invalid_argument("continuum.cells = " + std::to_string(opt.cells) +
                                " is too few: need at least 16 per band pair");
  }
  const double h = xiTotal / m;  // spacing in xi (= y when uniform)

  SteadyResult r;
  r.rate = p.rate;
  r.construction = binodal;
  r.cells = 2 * opt.bandPairs * m;
  r.warnings = rangeWarnings;

  StressStencil stencil(*p.curve, p.gradient, h);
  HalfPeriod hp;
  hp.stencil = &stencil;
  hp.m = m;
  hp.h = h;
  hp.rate = p.rate;
  hp.gExt.assign(m + 4, p.rate);
  hp.s.assign(m, 0.0);
  hp.jac.assign(m, 1.0);
  hp.ma.assign(m, 1.0);
  hp.mb.assign(m, 0.0);
  hp.me.assign(m, 1.0);
  r.halfY.resize(m);
  double hMin = h;
  double yPrev = 0.0, rhoPrev = mapped ? map.rho(0.0) : 1.0;
  for (int k = 0; k < m; ++k) {
    if (mapped) {
      const double y = map.inverse((k + 0.5) * h, yPrev + (k == 0 ? 0.5 : 1.0) * h / rhoPrev);
      const double rho = map.rho(y);
      yPrev = y;
      rhoPrev = rho;
      r.halfY[k] = y;
      hp.jac[k] = 1.0 / rho;
      hp.ma[k] = rho * rho;
      hp.mb[k] = map.rhoPrime(y);
      hp.me[k] = rho;
      hMin = std::min(hMin, h / rho);
    } else {
      r.halfY[k] = (k + 0.5) * h;
    }
  }
  r.halfJacobian = hp.jac;
  r.halfSpacing = h;

  // Initial guess: tanh at the lever rule, fast band at the left wall; or the previous state
  // moved by the lever rule and interpolated onto this grid.
  std::vector<double> g0(m);
  if (previous) {
    const auto& py = previous->halfY;
    const auto& pg = previous->halfRates;
    const double s0 = previous->halfRates.front() >= previous->halfRates.back() ? shift : -shift;
    for (int k = 0; k < m; ++k) {
      const double y = std::clamp(r.halfY[k] - s0, py.front(), py.back());
      const auto it = std::upper_bound(py.begin(), py.end(), y);
      const std::size_t i1 = std::min<std::size_t>(std::max<std::ptrdiff_t>(it - py.begin(), 1), py.size() - 1);
      const double t = (y - py[i1 - 1]) / (py[i1] - py[i1 - 1]);
      g0[k] = (1.0 - t) * pg[i1 - 1] + t * pg[i1];
    }
  } else {
    for (int k = 0; k < m; ++k) {
      g0[k] = 0.5 * (gl + gh) + 0.5 * (gh - gl) * std::tanh((leverY0 - r.halfY[k]) / w0);
    }
  }
  double mean = 0.0, weight = 0.0;
  for (int k = 0; k < m; ++k) {
    mean += g0[k] * hp.jac[k];
    weight += hp.jac[k];
  }
  mean /= weight;
  detail::Context ctx;
  const sunindextype n = m - 1;
  detail::Vector x(N_VNew_Serial(n, ctx));
  detail::Vector uScale(N_VNew_Serial(n, ctx));
  detail::Vector fScale(N_VNew_Serial(n, ctx));
  {
    double* xd = N_VGetArrayPointer(x.get());
    double u = 0.0;
    for (int k = 0; k < m - 1; ++k) {
      u += h * hp.jac[k] * (g0[k] - mean);
      xd[k] = u;
    }
  }
  const double deltaG = binodal->rateHigh - binodal->rateLow;
  const double stressScale =
      std::max({std::abs(binodal->stress),
                p.curve->stress(binodal->spinodalLow) - p.curve->stress(binodal->spinodalHigh),
                1e-300});
  // Scaled so that a unit scaled step changes the rates by about deltaG.
  N_VConst(1.0 / (deltaG * hMin), uScale.get());
  N_VConst(1.0 / stressScale, fScale.get());
  // The cell stress carries kappa/h^2 times the rates: its round-off bounds the attainable
  // residual.
  const double kappaMax =
      std::max(p.gradient.kappa(binodal->rateLow), p.gradient.kappa(binodal->rateHigh));
  // The rates are differences of u over h, so an error eps |u| in u becomes eps |u| / h in g and
  // 6 kappa eps |u| / h^3 in the stress.
  const double uMax = 0.25 * deltaG * halfPeriod;
  const double gMax = std::max(std::abs(binodal->rateHigh), std::abs(binodal->rateLow));
  const double roundOff = 8.0 * std::numeric_limits<double>::epsilon() *
                          (stressScale + 6.0 * kappaMax / (hMin * hMin) * (gMax + uMax / hMin)) /
                          stressScale;
  // Newton is asked for the requested tolerance; when round-off keeps the residual above it,
  // KINSOL stops on the step length instead (the rates then change by ~16 eps relative), and the
  // state is accepted if the residual is within the round-off bound.
  const double ftol = std::max(opt.tolerance, roundOff);
  const double stepTol = 16.0 * std::numeric_limits<double>::epsilon() * m;

  void* kin = KINCreate(ctx);
  struct KinDeleter {
    void* mem;
    ~KinDeleter() { KINFree(&mem); }
  } kinGuard{kin};
  detail::Matrix jac(SUNBandMatrix(n, 3, 3, ctx));
  detail::LinearSolver ls(SUNLinSol_Band(x.get(), jac.get(), ctx));
  detail::check(KINInit(kin, residualFn, x.get()), "KINInit");
  detail::check(KINSetUserData(kin, &hp), "KINSetUserData");
  detail::check(KINSetLinearSolver(kin, ls.get(), jac.get()), "KINSetLinearSolver");
  detail::check(KINSetJacFn(kin, jacobianFn), "KINSetJacFn");
  detail::check(KINSetErrHandlerFn(kin, silentErrors, nullptr), "KINSetErrHandlerFn");
  detail::check(KINSetFuncNormTol(kin, opt.tolerance), "KINSetFuncNormTol");
  detail::check(KINSetScaledStepTol(kin, stepTol), "KINSetScaledStepTol");
  detail::check(KINSetMaxSetupCalls(kin, opt.maxSetupCalls), "KINSetMaxSetupCalls");
  detail::check(KINSetNumMaxIters(kin, opt.maxIterations), "KINSetNumMaxIters");
  auto setFromRates = [&](const std::vector<double>& g) {
    double gm = 0.0, wsum = 0.0;
    for (int k = 0; k < m; ++k) {
      gm += g[k] * hp.jac[k];
      wsum += hp.jac[k];
    }
    gm /= wsum;
    double* xd = N_VGetArrayPointer(x.get());
    double u = 0.0;
    for (int k = 0; k < m - 1; ++k) {
      u += h * hp.jac[k] * (g[k] - gm);
      xd[k] = u;
    }
  };
  auto residualNow = [&] {
    hp.fillRates(N_VGetArrayPointer(x.get()));
    hp.fillStresses();
    double maxF = 0.0;
    for (int j = 0; j < m - 1; ++j) maxF = std::max(maxF, std::abs(hp.s[j + 1] - hp.s[j]));
    return maxF / stressScale;
  };
  long iters = 0, fevals = 0;
  // A line search that stalls at the round-off floor of the residual (flag -5, or a tiny step,
  // flag 2) leaves the state one or two Newton steps short of converged: the smooth part of the
  // error still contracts quadratically under full steps, so polish with up to three of them.
  auto newton = [&] {
    int f = KINSol(kin, x.get(), KIN_LINESEARCH, uScale.get(), fScale.get());
    long it = 0, fe = 0;
    KINGetNumNonlinSolvIters(kin, &it);
    KINGetNumFuncEvals(kin, &fe);
    iters += it;
    fevals += fe;
    if (f == KIN_LINESEARCH_NONCONV || f == KIN_STEP_LT_STPTOL) {
      KINSetNumMaxIters(kin, 3);
      KINSetScaledStepTol(kin, 0.0);
      const int g = KINSol(kin, x.get(), KIN_NONE, uScale.get(), fScale.get());
      KINGetNumNonlinSolvIters(kin, &it);
      KINGetNumFuncEvals(kin, &fe);
      iters += it;
      fevals += fe;
      KINSetNumMaxIters(kin, opt.maxIterations);
      KINSetScaledStepTol(kin, stepTol);
      if (g >= 0) f = g;
    }
    return f;
  };
  int flag = newton();
  if (residualNow() > 10.0 * ftol && !mapped && opt.relaxationFallback) {
    // Newton from the guess failed (stiff branches, a poor guess): relax the mirrored guess with
    // the constrained Allen-Cahn flow (which preserves the mirror symmetry) and polish again.
    std::vector<double> full(2 * m);
    for (int j = 0; j < 2 * m; ++j) full[j] = j < m ? g0[m - 1 - j] : g0[j - m];
    SteadyProblem q = p;
    q.height = 2.0 * halfPeriod;
    TransientOptions to;
    to.endTime = 1e5 * deltaG / stressScale;
    to.steadyTolerance = 1e-6;
    to.keepSnapshots = false;
    to.maxSteps = 20000;  // a fallback: bounded, an unconverged result is reported as such
    const TransientResult tr = relaxConstrained(q, full, to);
    r.relaxationSteps = tr.steps;
    setFromRates(std::vector<double>(tr.g.begin() + m, tr.g.end()));
    flag = newton();
  }
  r.newtonIterations = iters;
  r.functionEvaluations = fevals;
  r.jacobianEvaluations = hp.jacobians;
  r.solverFlag = flag;

  // Final state.
  r.residual = residualNow();
  double sMean = 0.0;
  for (double v : hp.s) sMean += v / m;
  const auto [sMin, sMax] = std::minmax_element(hp.s.begin(), hp.s.end());
  r.selectedStress = sMean;
  r.stressSpread = *sMax - *sMin;
  r.halfRates.assign(hp.gExt.begin() + 2, hp.gExt.begin() + 2 + m);
  r.converged = r.residual <= 10.0 * ftol;
  if (!r.converged) {
    r.message = "Newton (KINSOL flag " + std::to_string(flag) + ") did not converge: residual " +
                numberText(r.residual) + " after " + std::to_string(iters) + " iterations";
  }

  const HalfProfile a = analyzeHalfPeriodMapped(r);
  r.rateLow = a.rateLow;
  r.rateHigh = a.rateHigh;
  r.interfaceWidth = a.width;
  r.slopeWidth = a.slopeWidth;
  r.banded = r.converged && a.amplitude > 1e-6 * deltaG;
  if (r.converged && !r.banded) {
    r.message = "no banding: Newton converged to the homogeneous state (box too small for an "
                "interface pair, or the rate too close to the binodal: the banded branch ended)";
  }
  r.fractionHigh = a.fastLeft ? a.interface / halfPeriod : 1.0 - a.interface / halfPeriod;
  r.fractionHighLever = (p.rate - a.rateLow) / (a.rateHigh - a.rateLow);
  if (!r.banded) r.fractionHigh = r.fractionHighLever = p.rate >= 0.5 * (binodal->rateLow + binodal->rateHigh) ? 1.0 : 0.0;
  r.cellsPerWidth = (r.banded ? r.interfaceWidth : w0) / hMin;
  if (r.cellsPerWidth < 4.0) {
    r.warnings.push_back("the interface is only " + numberText(r.cellsPerWidth) +
                         " cells wide (w/h < 4): the answer is grid dependent; refine "
                         "continuum.cells");
  }
  // Unfold to the full period: mirror, then repeat.
  const int full = 2 * opt.bandPairs * m;
  r.y.resize(full);
  r.g.resize(full);
  for (int j = 0; j < full; ++j) {
    const int q = j % (2 * m);
    const double offset = (j / (2 * m)) * 2.0 * halfPeriod;
    r.y[j] = offset + (q < m ? halfPeriod - r.halfY[m - 1 - q] : halfPeriod + r.halfY[q - m]);
    r.g[j] = q < m ? r.halfRates[m - 1 - q] : r.halfRates[q - m];
  }
  if (r.banded) {
    for (int pair = 0; pair < opt.bandPairs; ++pair) {
      r.interfaces.push_back(pair * 2.0 * halfPeriod + halfPeriod - a.interface);
      r.interfaces.push_back(pair * 2.0 * halfPeriod + halfPeriod + a.interface);
    }
  }
  if (!r.converged) {
    // No steady state found: report the homogeneous flow (always a steady solution), not the
    // failed iterate; the message says what happened.
    SteadyResult flat = homogeneous(p, r.message);
    flat.converged = false;
    flat.construction = r.construction;
    flat.warnings = r.warnings;
    flat.residual = r.residual;
    flat.cells = r.cells;
    flat.newtonIterations = r.newtonIterations;
    flat.functionEvaluations = r.functionEvaluations;
    flat.jacobianEvaluations = r.jacobianEvaluations;
    flat.relaxationSteps = r.relaxationSteps;
    flat.solverFlag = r.solverFlag;
    flat.fractionHigh = flat.fractionHighLever = r.fractionHigh;
    r = std::move(flat);
  }
  r.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::vector<SteadyResult> solveSteadySweep(const SteadyProblem& problem,
                                           const std::vector<double>& rates,
                                           const SteadyOptions& options) {
  std::vector<SteadyResult> results(rates.size());
  SteadyProblem p = problem;
  for (double rate : rates) {
    p.rate = rate;
    validateProblem(p);
  }
  const auto binodal = equalAreaPair(*problem.curve, problem.gradient,
                                     rates.empty() ? 0.0 : rates.front());
  const double mid = binodal ? 0.5 * (binodal->rateLow + binodal->rateHigh) : 0.0;
  std::vector<std::size_t> below, above;
  for (std::size_t i = 0; i < rates.size(); ++i) (rates[i] < mid ? below : above).push_back(i);
  std::sort(below.begin(), below.end(), [&](auto a, auto b) { return rates[a] > rates[b]; });
  std::sort(above.begin(), above.end(), [&](auto a, auto b) { return rates[a] < rates[b]; });
  for (const auto* chain : {&below, &above}) {
    std::optional<SteadyResult> last;
    for (std::size_t idx : *chain) {
      p.rate = rates[idx];
      SteadyResult r;
      if (last) {
        r = solveSteady(p, options, &*last);
        if (r.banded) r.message = "banded state reached by continuation in the rate";
      }
      if (!r.banded) r = solveSteady(p, options);
      if (!r.banded && last && r.construction && p.rate > r.construction->rateLow &&
          p.rate < r.construction->rateHigh) {
        // Walk from the last banded state in halving steps.
        SteadyResult cur = *last;
        double step = p.rate - cur.rate;
        int halvings = 0;
        while (std::abs(p.rate - cur.rate) > 0.0 && halvings < 8) {
          SteadyProblem q = p;
          q.rate = std::abs(step) >= std::abs(p.rate - cur.rate) ? p.rate : cur.rate + step;
          SteadyResult next = solveSteady(q, options, &cur);
          if (next.banded) {
            next.newtonIterations += cur.rate == last->rate ? 0 : cur.newtonIterations;
            cur = next;
          } else {
            step *= 0.5;
            ++halvings;
          }
        }
        if (cur.rate == p.rate && cur.banded) {
          cur.message = "banded state reached by continuation in the rate";
          r = cur;
        } else {
          r.message = "the banded branch ended between rate " + numberText(cur.rate) + " and " +
                      numberText(p.rate) + " (continuation failed; " + r.message + ")";
        }
      }
      if (r.banded) last = r;
      results[idx] = std::move(r);
    }
  }
  return results;
}

}  // namespace rheoband::continuum
