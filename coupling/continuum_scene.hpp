#pragma once
// Reads the continuum section of a scene (docs/continuum.md): box, rates, gradient term, grid and
// the flow curve (an analytic model with its parameters, or a fit file from `rheoband fit`).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "continuum/steady.hpp"
#include "continuum/surface.hpp"
#include "coupling/fit.hpp"
#include "coupling/scene.hpp"
#include "coupling/summary.hpp"
#include "coupling/surface_data.hpp"

namespace rheoband::coupling {

// Which model `rheoband predict` uses (continuum.model).
enum class ContinuumModel { kAuto, kOneField, kTwoField };
std::string continuumModelName(ContinuumModel model);

struct ContinuumScene {
  continuum::SteadyProblem problem;  // problem.rate = rates.front()
  std::vector<double> rates;         // continuum.rate, or the list continuum.rates
  continuum::SteadyOptions options;
  std::string curveSource = "scene";  // "scene", or the fit file's path
  // flow_curve.model = "surface": the measured surface (problem.curve is then its constant-volume
  // curve sigma(gdot, phi_bar), which the one-field model uses), phi_bar and kappa_phi.
  std::shared_ptr<const continuum::FlowSurface> surface;
  double phiMean = 0.0;           // continuum.phi
  double kappaPhi = 0.0;          // continuum.kappa_phi
  ContinuumModel model = ContinuumModel::kAuto;  // continuum.model
  int bootstrapSamples = 32;      // continuum.bootstrap_samples
  std::uint64_t bootstrapSeed = 1;  // continuum.bootstrap_seed
};

ContinuumScene readContinuumScene(const Scene& scene);

// continuum.model, continuum.kappa_phi, continuum.bootstrap_samples and continuum.bootstrap_seed
// into `cs` (readContinuumScene, and the pipeline's prediction on a measured surface).
void readSurfaceModelKeys(const Scene& scene, ContinuumScene& cs);

// A flow-curve file: {"model": name, "parameters": {name: value}, "rate_range": [lo, hi]}.
// Models of the fit registry (coupling/fit_models.hpp) are read by loadFittedCurve; the analytic
// models of continuum/flow_curve.hpp are accepted too. rate_range, when present, is the data
// range: rates outside it are errors.
std::shared_ptr<const continuum::FlowCurve> loadFlowCurveFile(const std::string& path);

// surface.json (docs/continuum.md): phi [m], rate [n], stress_xy [m][n], pressure [m][n],
// stress_xy_sem, pressure_sem (optional: without them there is no bootstrap spread), scene.
// Errors are one line naming the file and the field.
continuum::SurfaceGrid loadSurfaceFile(const std::string& path);
// The same from a surface in memory (`rheoband surface`'s result); `origin` names it in errors.
continuum::SurfaceGrid continuumSurfaceGrid(const Surface& surface, const std::string& origin);

// A fitted curve seen through the continuum's flow-curve interface (for resampled predictions).
std::shared_ptr<const continuum::FlowCurve> asContinuumCurve(std::unique_ptr<FittedCurve> fit);

Json continuumCurveJson(const continuum::FlowCurve& curve);

}  // namespace rheoband::coupling
