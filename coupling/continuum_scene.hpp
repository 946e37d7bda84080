#pragma once
// Reads the continuum section of a scene (docs/continuum.md): box, rates, gradient term, grid and
// the flow curve (an analytic model with its parameters, or a fit file from `rheoband fit`).
#include <string>
#include <vector>

#include "continuum/steady.hpp"
#include "coupling/fit.hpp"
#include "coupling/scene.hpp"
#include "coupling/summary.hpp"

namespace rheoband::coupling {

struct ContinuumScene {
  continuum::SteadyProblem problem;  // problem.rate = rates.front()
  std::vector<double> rates;         // continuum.rate, or the list continuum.rates
  continuum::SteadyOptions options;
  std::string curveSource = "scene";  // "scene", or the fit file's path
};

ContinuumScene readContinuumScene(const Scene& scene);

// A flow-curve file: {"model": name, "parameters": {name: value}, "rate_range": [lo, hi]}.
// Models of the fit registry (coupling/fit_models.hpp) are read by loadFittedCurve; the analytic
// models of continuum/flow_curve.hpp are accepted too. rate_range, when present, is the data
// range: rates outside it are errors.
std::shared_ptr<const continuum::FlowCurve> loadFlowCurveFile(const std::string& path);

// A fitted curve seen through the continuum's flow-curve interface (for resampled predictions).
std::shared_ptr<const continuum::FlowCurve> asContinuumCurve(std::unique_ptr<FittedCurve> fit);

// The keys readContinuumScene reads (for knownSceneKeys).
const std::vector<std::string>& continuumSceneKeys();

Json continuumCurveJson(const continuum::FlowCurve& curve);

}  // namespace rheoband::coupling
