#pragma once
// A flow curve: one steady-shear run per rate, rates run side by side on the available cores
// (each single-threaded; results do not depend on it), each run judged stationary from its own
// data. Writes DIR/rate_K/{shear.h5,summary.json}, DIR/flowcurve.h5 and DIR/summary.json whose
// `points` list holds per rate `rate` and the keys of `rheoband shear`.
#include <cstdint>
#include <string>
#include <vector>

#include "coupling/particle_scene.hpp"
#include "coupling/scene.hpp"
#include "coupling/steady_state.hpp"
#include "coupling/summary.hpp"

namespace rheoband::coupling {

Json runFlowCurve(const Scene& scene, const std::string& outDir, bool fresh);

// Rates of a flow-curve scene: shear.rates, or shear.rate_min/rate_max/rate_count (log-spaced).
std::vector<double> flowCurveRates(const Scene& scene);

// One steady-shear run of a sweep (flowcurve, surface): its state point, seed and folder.
struct SweepRun {
  double phi = 0.0;
  double rate = 0.0;
  std::uint64_t seed = 0;
  std::string dir;        // shear.h5, checkpoint.bin and the run's summary.json go here
  std::string sceneNote;  // appended to the scene text stored with the run (and its checkpoint)
  std::string name;       // e.g. "rate 0.001": in its progress line and its error
};

struct SweepPoint {
  SteadyWindow window;  // the stationary window, judged as in detectSteadyState
  std::uint64_t seed = 0;
};

// Runs side by side on `workers` std::threads, each single-threaded; a point per run, in the
// order of `runs`. Each run's DIR/summary.json holds steadyJson and `seed`; one line per finished
// run on stderr ("COMMAND: NAME seed S  stress_xy ..."). A failed run throws "NAME: what" after
// all others have finished.
std::vector<SweepPoint> runSweep(const ParticleScene& ps, const std::vector<SweepRun>& runs,
                                 int workers, const std::string& sceneText, bool fresh,
                                 const std::string& command);

// The summary point of one run: steadyJson and `seed`.
Json sweepPointJson(const SweepPoint& point);

// One point from the points of several seeds of the same state point: every {"mean", "sem"}
// key combined by combineSeeds, `stationary` true when every seed is, `wall_seconds` summed,
// `seeds` listed. One seed's point is returned unchanged.
Json combineSeedPoints(const std::vector<Json>& seeds);

// flowcurve.parallel (default: the hardware's cores).
int sweepWorkers(const Scene& scene);

}  // namespace rheoband::coupling
