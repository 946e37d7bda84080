#pragma once
// `rheoband import lammps DIR`: a finished run of an exported input (coupling/lammps_export.hpp)
// read back into rheoband's results. The sampled series go through the engine's own analysis
// (the stage windows and block averages of particle/shear_run.hpp, the steady-state judgement of
// coupling/steady_state.hpp), the dumps through its profiles and band analysis
// (particle/observables/), so the summary has the keys of `shear` and the points of `band`.
#include <string>
#include <vector>

#include "coupling/lammps_export.hpp"
#include "coupling/steady_state.hpp"
#include "coupling/summary.hpp"
#include "particle/observables/band_analysis.hpp"
#include "particle/observables/flow_profiles.hpp"
#include "particle/shear_run.hpp"

namespace rheoband::coupling {

// The sampled series of an export's stages as the engine records them (global step, time,
// strain, the series of particle::thermoNames()) with each stage's measurement-window summary.
// Throws std::invalid_argument naming the file for a missing, foreign or incomplete series.
particle::ShearRunResult readLammpsSeries(const LammpsExport& plan, const std::string& dir);

// Profiles of a stage's measurement window from its dump, in the windows of band.window_strain.
particle::FlowProfilesResult readLammpsProfiles(const LammpsExport& plan, const std::string& dir,
                                                std::size_t stage);

// Time and processes of the run from DIR/log.lammps (its "Loop time" lines); absent: zeros.
struct LammpsTiming {
  double loopSeconds = 0;
  int processes = 0;
  long long steps = 0;
};
LammpsTiming readLammpsTiming(const std::string& logPath);

// The summary of `import lammps`: the keys of `shear` for a one-stage run (the measurement
// window, and `steady`: the window judged from the data), and `points`, one per stage, with the
// keys of `band` (stage means, band fit, threshold fraction, band densities, profiles).
Json importLammps(const std::string& dir);

// importLammps written to OUT through an OutputFolder.
void writeLammpsImport(const std::string& dir, const std::string& out);

}  // namespace rheoband::coupling
