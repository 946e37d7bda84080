#pragma once
// `rheoband export lammps`: a scene of the engine's model as a LAMMPS input that stock LAMMPS runs
// unchanged (`lmp -in in.lammps`, or under mpirun), with rheoband's own initial configuration and
// protocol. docs/scaling.md describes the files; `rheoband import lammps` reads the run back.
//
// The model in LAMMPS terms:
//   - eq. (1) as `pair_style table linear M` (one section per pair of sizes), tabulated uniform in
//     r^2 from kTableInnerFraction d_ij to the cutoff d_ij (1 + 2u) with the internal table's
//     nodes on the file's nodes, so LAMMPS interpolates F/r and V linearly in r^2 between exact
//     values;
//   - eq. (2) as `pair_style granular` with kn = 0 and `damping velocity` b (normal, on overlaps
//     only), overlaid with `hybrid/overlay`;
//   - Lees-Edwards shear as `fix deform 1 xy erate RATE remap v flip yes` from the affine profile.
// Each stage resets the timestep to 0, so the sample and dump steps count from the stage start as
// the engine's do.
#include <string>
#include <vector>

#include "coupling/band.hpp"
#include "coupling/scene.hpp"
#include "coupling/summary.hpp"
#include "particle/state.hpp"

namespace rheoband::coupling {

// Table points per pair of sizes and where the table starts (x = r / d_ij). The engine stops a
// run with an overlap below x = 0.1, so the table covers every separation the engine accepts;
// 65536 points keep linearly interpolated forces within 5e-7 of eq. (1) away from x = 1 + u.
constexpr int kTablePoints = 65536;
constexpr double kTableInnerFraction = 0.1;

// One section of the table file: eq. (1) for one pair diameter.
struct PotentialTable {
  std::string name;     // section keyword, e.g. D_0_1 (species 0 with species 1)
  double diameter = 0;  // d_ij
  double inner = 0, cutoff = 0;  // r range
  std::vector<double> r, energy, force;  // force = -dV/dr
};

PotentialTable potentialTable(const std::string& name, double diameter, double u, int points);

// The parts of `pair_style table` that rheoband reads back (tests read the written file).
std::vector<PotentialTable> readPotentialTables(const std::string& path);

// One stage as LAMMPS runs it: steps counted from the stage start.
struct LammpsStage {
  double rate = 0;
  double transientStrain = 0, measureStrain = 0;
  long long transientSteps = 0, measureSteps = 0;
  long long sampleEvery = 0;  // the fix ave/time interval (the engine's sampling interval)
  long long dumpEvery = 0;    // frames with velocities and image flags in the measurement window
  std::string seriesFile, dumpFile;
};

// What an export writes, resolved from the scene. Throws std::invalid_argument (one line naming
// the key) for a scene the export cannot express.
struct LammpsExport {
  BandScene band;
  std::string sceneText;  // the resolved scene
  double length = 0;
  std::vector<LammpsStage> stages;
};

LammpsExport planLammpsExport(const Scene& scene);

// DIR/rheoband_export.json: the plan, which `import lammps` reads with the run's files.
Json lammpsExportJson(const LammpsExport& plan);
LammpsExport lammpsExportFromJson(const Json& j, const std::string& where);

// Writes in.lammps, the data file (the relaxed start with the affine velocities), the table and
// rheoband_export.json into `dir` (an OutputFolder, committed when all are written).
void writeLammpsExport(const Scene& scene, const std::string& dir, const std::vector<std::string>& inputs);

// File names inside an export folder.
inline constexpr const char* kLammpsInput = "in.lammps";
inline constexpr const char* kLammpsData = "data.lammps";
inline constexpr const char* kLammpsTable = "potential.table";
inline constexpr const char* kLammpsPlan = "rheoband_export.json";

}  // namespace rheoband::coupling
