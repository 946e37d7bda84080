#pragma once
// A flow curve: one steady-shear run per rate, rates run side by side on the available cores
// (each single-threaded; results do not depend on it), each run judged stationary from its own
// data. Writes DIR/rate_K/{shear.h5,summary.json}, DIR/flowcurve.h5 and DIR/summary.json whose
// `points` list holds per rate `rate` and the keys of `rheoband shear`.
#include <string>

#include "coupling/scene.hpp"
#include "coupling/summary.hpp"

namespace rheoband::coupling {

Json runFlowCurve(const Scene& scene, const std::string& outDir, bool fresh);

// Rates of a flow-curve scene: shear.rates, or shear.rate_min/rate_max/rate_count (log-spaced).
std::vector<double> flowCurveRates(const Scene& scene);

}  // namespace rheoband::coupling
