// continuum_bench MODE [REFDIR]: error against wall time over grid and tolerance sweeps.
//   steady-cubic  cubic flow curve, L/w = 70, f = 1/2: errors against the exact tanh profile
//   steady-bump   0.1 g + 2 g exp(-g), kappa = 2e-3, L = 20, Gamma = 3: errors against the
//                 40500-cell solution (written to REFDIR/bump_reference.txt for the scipy peer)
//   transient     momentum form on the cubic from a distorted band pair to t = 0.5: errors
//                 against a 40500-cell, rtol 1e-12 run (REFDIR/transient_reference.txt)
//   transient-spectral  the same transient with the Fourier pseudo-spectral momentum form
//                 (continuum/spectral.hpp), same reference (read from REFDIR if there)
//   transient-one CELLS RTOL [T] / spectral-one POINTS RTOL [T]  one run to T (0.5), no
//                 reference (profiling)
// Optional ARGS 3, 4: the steady grid clustering B and width factor (SteadyOptions).
// Each line: {"case", "clustering", "cells", "tolerance", "stress_error", "profile_error", "width_error",
// "seconds"} with seconds the best of several repeats. The grids are odd divisors of the
// reference grid, so every coarse cell centre is a reference cell centre.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "continuum/steady.hpp"
#include "continuum/spectral.hpp"
#include "continuum/transient.hpp"

using namespace rheoband::continuum;

namespace {

double gClustering = 0.0;  // argv[3]: B of SteadyOptions::clustering (0: uniform grid)
double gClusterWidth = 3.0;  // argv[4]

template <class F>
double bestSeconds(F&& run) {
  double best = 1e300;
  double total = 0.0;
  for (int rep = 0; rep < 20 && (rep < 3 || total < 0.3); ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    run();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, s);
    total += s;
  }
  return best;
}

void line(const char* name, int cells, double tol, double es, double ep, double ew, double sec) {
  std::printf(
      "{\"case\": \"%s\", \"clustering\": %g, \"cells\": %d, \"tolerance\": %.3g, \"stress_error\": %.3e, "
      "\"profile_error\": %.3e, \"width_error\": %.3e, \"seconds\": %.4e}\n",
      name, gClustering, cells, tol, es, ep, ew, sec);
  std::fflush(stdout);
}

const std::vector<int> kGrids = {180, 300, 500, 900, 1500, 2700, 4500, 8100, 13500};
const std::vector<int> kMappedGrids = {60, 100, 140, 200, 280, 400, 560, 800, 1120, 1600};

// Six-point Lagrange interpolation of a uniform cell-centred profile on [0, H] (mirror ends).
double interpolate(const std::vector<double>& g, double height, double y) {
  const int n = static_cast<int>(g.size());
  const double h = height / n;
  const double t = y / h - 0.5;
  const int k0 = static_cast<int>(std::floor(t)) - 2;
  auto at = [&](int k) { return g[k < 0 ? -k - 1 : (k >= n ? 2 * n - 1 - k : k)]; };
  double sum = 0.0;
  for (int i = 0; i < 6; ++i) {
    double l = 1.0;
    for (int j = 0; j < 6; ++j) {
      if (j != i) l *= (t - (k0 + j)) / static_cast<double>(i - j);
    }
    sum += l * at(k0 + i);
  }
  return sum;
}


// The steady solver over the benchmark's grids and tolerances: errors of the selected stress,
// of the half profile (against exactRate(result, k) at the k-th half-cell) and of the width.
template <class ExactRate>
void sweepSteady(const char* name, const SteadyProblem& p, double exactStress, double exactWidth,
                 ExactRate exactRate) {
  for (int cells : gClustering > 0.0 ? kMappedGrids : kGrids) {
    for (double tol : {1e-6, 1e-9, 1e-12}) {
      SteadyOptions o;
      o.cells = cells;
      o.tolerance = tol;
      o.clustering = gClustering;
      o.clusterWidth = gClusterWidth;
      SteadyResult r;
      const double sec = bestSeconds([&] { r = solveSteady(p, o); });
      double ep = 0.0;
      for (std::size_t k = 0; k < r.halfRates.size(); ++k) {
        ep = std::max(ep, std::abs(r.halfRates[k] - exactRate(r, k)));
      }
      line(name, cells, tol, std::abs(r.selectedStress - exactStress), ep,
           std::abs(r.interfaceWidth / exactWidth - 1.0), sec);
    }
  }
}

void steadyCubic() {
  SteadyProblem p;
  p.curve = std::make_shared<CubicCurve>(1.0, 1.0, 1.0, 2.0);
  p.gradient.kappa0 = 1e-2;
  const double w = std::sqrt(2.0 * p.gradient.kappa0);
  p.height = 70.0 * w;
  p.rate = 2.0;
  sweepSteady("steady-cubic", p, 1.0, w, [&](const SteadyResult& r, std::size_t k) {
    return 2.0 + std::tanh((0.25 * p.height - r.halfY[k]) / w);
  });
}

void writeProfile(const std::string& path, double height, const std::vector<double>& g,
                  double stress, double width) {
  std::ofstream out(path);
  out.precision(17);
  out << "# height " << height << " cells " << g.size() << " stress " << stress << " width "
      << width << "\n";
  for (double v : g) out << v << "\n";
}

void steadyBump(const std::string& refDir) {
  SteadyProblem p;
  p.curve = std::make_shared<BumpCurve>(0.1, 2.0, 1.0);
  p.gradient.kappa0 = 2e-3;
  p.height = 20.0;
  p.rate = 3.0;
  constexpr int kRef = 40500;
  SteadyOptions ro;
  ro.cells = kRef;
  ro.tolerance = 1e-14;
  const SteadyResult ref = solveSteady(p, ro);
  if (!refDir.empty()) {
    writeProfile(refDir + "/bump_reference.txt", p.height / 2.0, ref.halfRates, ref.selectedStress,
                 ref.interfaceWidth);
  }
  sweepSteady("steady-bump", p, ref.selectedStress, ref.interfaceWidth,
              [&](const SteadyResult& r, std::size_t k) {
                return interpolate(ref.halfRates, 0.5 * p.height, r.halfY[k]);
              });
}

// g0 = 2 + 0.9 [tanh((y - L/4)/(1.5 w)) - tanh((y - 3L/4)/(1.5 w)) - 1], L = 10, w = sqrt(2 kappa).
std::vector<double> transientStart(int cells, double height, double w) {
  std::vector<double> g(cells);
  for (int i = 0; i < cells; ++i) {
    const double y = (i + 0.5) * height / cells;
    g[i] = 2.0 + 0.9 * (std::tanh((y - 0.25 * height) / (1.5 * w)) -
                        std::tanh((y - 0.75 * height) / (1.5 * w)) - 1.0);
  }
  return g;
}

std::vector<double> transientReference(const std::string& refDir, const SteadyProblem& p,
                                       double w);

void transient(const std::string& refDir) {
  SteadyProblem p;
  p.curve = std::make_shared<CubicCurve>(1.0, 1.0, 1.0, 2.0);
  p.gradient.kappa0 = 1e-2;
  p.height = 10.0;
  p.rate = 2.0;
  const double w = std::sqrt(2.0 * p.gradient.kappa0);
  constexpr int kRef = 40500;
  TransientOptions o;
  o.endTime = 0.5;
  o.outputTimes = {0.5};
  o.keepSnapshots = false;
  TransientResult ref;
  ref.g = transientReference(refDir, p, w);
  for (int cells : {180, 300, 500, 900, 1500, 2700, 4500, 8100}) {
    for (double tol : {1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
      TransientOptions oc = o;
      oc.relativeTolerance = tol;
      oc.absoluteTolerance = tol * 1e-2;
      const auto g0 = transientStart(cells, p.height, w);
      TransientResult r;
      const double sec = bestSeconds([&] { r = integrateMomentum(p, g0, oc); });
      const int ratio = kRef / cells;
      double ep = 0.0;
      for (int k = 0; k < cells; ++k) ep = std::max(ep, std::abs(r.g[k] - ref.g[ratio * k + ratio / 2]));
      line("transient", cells, tol, 0.0, ep, 0.0, sec);
    }
  }
}

// The 40500-cell reference of the transient: read from REFDIR/transient_reference.txt when the
// `transient` mode wrote it, else computed (and written when REFDIR is given).
std::vector<double> transientReference(const std::string& refDir, const SteadyProblem& p,
                                       double w) {
  if (!refDir.empty()) {
    std::ifstream in(refDir + "/transient_reference.txt");
    std::string header;
    if (in && std::getline(in, header)) {
      std::vector<double> g;
      for (double v; in >> v;) g.push_back(v);
      if (g.size() == 40500) return g;
    }
  }
  TransientOptions o;
  o.endTime = 0.5;
  o.outputTimes = {0.5};
  o.keepSnapshots = false;
  o.relativeTolerance = 1e-12;
  o.absoluteTolerance = 1e-14;
  const TransientResult ref = integrateMomentum(p, transientStart(40500, p.height, w), o);
  if (!refDir.empty()) writeProfile(refDir + "/transient_reference.txt", p.height, ref.g, 0, 0);
  return ref.g;
}

// Six-point Lagrange interpolation of a periodic cell-centred profile on [0, L) at y (exact at
// the cell centres; ~1e-16 between them on the 40500-cell reference, h/w = 1.7e-3).
double interpolatePeriodic(const std::vector<double>& g, double height, double y) {
  const int n = static_cast<int>(g.size());
  const double t = y / (height / n) - 0.5;
  const int k0 = static_cast<int>(std::floor(t)) - 2;
  double sum = 0.0;
  for (int i = 0; i < 6; ++i) {
    double l = 1.0;
    for (int j = 0; j < 6; ++j) {
      if (j != i) l *= (t - (k0 + j)) / static_cast<double>(i - j);
    }
    sum += l * g[((k0 + i) % n + n) % n];
  }
  return sum;
}

// The same transient with the Fourier pseudo-spectral momentum form (continuum/spectral.hpp) on
// N points (cell centres of N uniform cells); same reference, same error (max over the points of
// |g - g_ref| at t = 0.5, the reference interpolated where N does not divide 40500 oddly).
void transientSpectral(const std::string& refDir) {
  SteadyProblem p;
  p.curve = std::make_shared<CubicCurve>(1.0, 1.0, 1.0, 2.0);
  p.gradient.kappa0 = 1e-2;
  p.height = 10.0;
  p.rate = 2.0;
  const double w = std::sqrt(2.0 * p.gradient.kappa0);
  const std::vector<double> ref = transientReference(refDir, p, w);
  TransientOptions o;
  o.endTime = 0.5;
  o.outputTimes = {0.5};
  o.keepSnapshots = false;
  // Tolerances in steps of about 2 (both peers use the same list): at a decade spacing the
  // cheapest point below a target error is a matter of luck.
  for (int cells : {108, 180, 200, 216, 240, 256, 270, 300, 324, 360, 400, 540, 900, 1500}) {
    for (double tol : {1e-5, 5e-6, 2e-6, 1e-6, 5e-7, 2e-7, 1e-7, 5e-8, 2e-8, 1e-8, 5e-9, 2e-9,
                       1e-9, 1e-10, 1e-11}) {
      if (cells >= 900 && tol > 1e-9) continue;
      TransientOptions oc = o;
      oc.relativeTolerance = tol;
      oc.absoluteTolerance = tol * 1e-2;
      const auto g0 = transientStart(cells, p.height, w);
      TransientResult r;
      const double sec = bestSeconds([&] { r = integrateMomentumSpectral(p, g0, oc); });
      double ep = 0.0;
      for (int k = 0; k < cells; ++k) {
        ep = std::max(ep, std::abs(r.g[k] - interpolatePeriodic(ref, p.height, r.y[k])));
      }
      std::printf(
          "{\"case\": \"transient-spectral\", \"clustering\": 0, \"cells\": %d, \"tolerance\": "
          "%.3g, \"stress_error\": 0, \"profile_error\": %.3e, \"width_error\": 0, "
          "\"seconds\": %.4e, \"steps\": %ld, \"rhs\": %ld, \"linear_iterations\": %ld, "
          "\"preconditioner_setups\": %ld, \"status\": %d}\n",
          cells, tol, ep, sec, r.steps, r.residualEvaluations, r.linearIterations,
          r.jacobianEvaluations, r.message.empty() ? 0 : 1);
      std::fflush(stdout);
    }
  }
}

// One momentum-form run (no reference), for profiling: prints steps and time.
void transientOne(int cells, double tol, bool spectral, double endTime) {
  SteadyProblem p;
  p.curve = std::make_shared<CubicCurve>(1.0, 1.0, 1.0, 2.0);
  p.gradient.kappa0 = 1e-2;
  p.height = 10.0;
  p.rate = 2.0;
  const double w = std::sqrt(2.0 * p.gradient.kappa0);
  TransientOptions o;
  o.endTime = endTime;
  o.outputTimes = {endTime};
  o.keepSnapshots = false;
  o.relativeTolerance = tol;
  o.absoluteTolerance = tol * 1e-2;
  const auto g0 = transientStart(cells, p.height, w);
  TransientResult r;
  const double sec = bestSeconds([&] {
    r = spectral ? integrateMomentumSpectral(p, g0, o) : integrateMomentum(p, g0, o);
  });
  std::printf("{\"cells\": %d, \"tolerance\": %.3g, \"steps\": %ld, \"rhs\": %ld, "
              "\"jacobians\": %ld, \"linear_iterations\": %ld, \"seconds\": %.4e, "
              "\"message\": \"%s\"}\n",
              cells, tol, r.steps, r.residualEvaluations, r.jacobianEvaluations,
              r.linearIterations, sec, r.message.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "steady-cubic";
  const std::string refDir = argc > 2 && std::string(argv[2]) != "-" ? argv[2] : "";
  if (argc > 3) gClustering = std::atof(argv[3]);
  if (argc > 4) gClusterWidth = std::atof(argv[4]);
  if (mode == "steady-cubic") steadyCubic();
  else if (mode == "steady-bump") steadyBump(refDir);
  else if (mode == "transient") transient(refDir);
  else if (mode == "transient-spectral") transientSpectral(refDir);
  else if (mode == "transient-one" || mode == "spectral-one") {
    transientOne(std::atoi(argv[2]), std::atof(argv[3]), mode == "spectral-one",
                 argc > 4 ? std::atof(argv[4]) : 0.5);
  }
  else {
    std::fprintf(stderr, "usage: continuum_bench steady-cubic|steady-bump|transient [REFDIR]\n");
    return 2;
  }
  return 0;
}
