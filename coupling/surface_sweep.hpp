#pragma once
// `rheoband surface`: small-N steady shear on the grid surface.phis x shear.rates, every run
// side by side on the cores and judged stationary as in a flow curve (runSweep); with
// flowcurve.seeds = K each grid point combines K seeds (combineSeeds). Writes
// DIR/phi_II_rate_JJ[_seed_R]/{shear.h5,summary.json}, DIR/surface.json (coupling/surface_data.hpp)
// and DIR/summary.json with a `points` list (phi-major; per point `phi` and the keys of a flow-curve
// point).
#include <cstddef>
#include <string>
#include <vector>

#include "coupling/scene.hpp"
#include "coupling/surface_data.hpp"
#include "coupling/summary.hpp"

namespace rheoband::coupling {

struct SurfaceGrid {
  std::vector<double> phis;   // surface.phis: each in (0, 1), increasing, at least 2
  std::vector<double> rates;  // shear.rates (or rate_min/rate_max/rate_count): increasing, at least 2
  std::size_t seeds = 1;      // flowcurve.seeds
};

SurfaceGrid readSurfaceGrid(const Scene& scene);

// Run k of the grid point (i, j), seed replica r: k = (i * rates + j) * seeds + r; its seed is
// system.seed + k (every run an independent sample).
std::size_t surfaceRunIndex(const SurfaceGrid& grid, std::size_t i, std::size_t j, std::size_t r);

struct SurfaceResult {
  Surface surface;
  Json summary;  // summary.json
};

SurfaceResult runSurface(const Scene& scene, const std::string& outDir, bool fresh);

}  // namespace rheoband::coupling
