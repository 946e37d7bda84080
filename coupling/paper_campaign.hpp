#pragma once
// The paper-parameter campaign (`rheoband validate --paper`): the runs of Irani, Chaudhuri and
// Heussinger at their own state points (u = 2e-4 and 7e-4, b = 2, N = 1000, their strain
// windows, rates down to 1e-6), each a resumable steady-shear run in its own folder
// DIR/runs/KEY. The plan is a typed list of runs ordered so that the checks needing the fewest
// particle-steps are complete first; the checks (paper_checks.hpp) read the finished runs.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "coupling/summary.hpp"

namespace rheoband::coupling {

// One run of the campaign. `checks` names every check that reads it.
struct PaperRunSpec {
  double phi = 0.0;
  double u = 0.0;
  double rate = 0.0;
  std::uint64_t seed = 1;
  long long n = 1000;
  double damping = 2.0;
  double dt = 0.02;
  double transientStrain = 2.0;
  double measureStrain = 6.0;
  std::vector<std::string> checks;
  std::string group;  // the check it is scheduled for: the first in run order that reads it

  std::string key() const;    // folder name, e.g. "u2e-04_phi0.7000_rate1e-05_seed1"
  std::string sceneText() const;  // TOML of the run, stored with it and in its checkpoint
  long long steps() const;         // relaxation plus (transient + measure) / (rate dt)
  double particleSteps() const;    // n * steps()
};

struct MeasuredValue {
  double mean = 0.0;
  double sem = 0.0;
};

// The numbers of a finished run (from its summary.json).
struct PaperRunResult {
  PaperRunSpec spec;
  MeasuredValue stress, pressure, energy, z, zRep, zAtt, mu;
  bool stationary = true;
  double wallSeconds = 0.0;
  long long steps = 0;
};

struct CampaignData {
  std::vector<PaperRunSpec> planned;
  std::vector<PaperRunResult> finished;
  // The finished run of this state point, or nullptr.
  const PaperRunResult* find(double phi, double u, double rate, std::uint64_t seed = 1) const;
};

// The campaign's time step, chosen from the dt table of docs/validation.md.
inline constexpr double kPaperDt = 0.02;

// The campaign at time step dt, in run order.
std::vector<PaperRunSpec> paperCampaign(double dt = kPaperDt);

// Particle-steps and estimated CPU hours per group (PaperRunSpec::group) and in total, as printed by `validate --paper --dry-run`.
struct CampaignEstimate {
  struct Group {
    std::string check;
    int runs = 0;
    double particleSteps = 0.0;
    double cpuHours = 0.0;
  };
  std::vector<Group> groups;
  double particleSteps = 0.0;
  double cpuHours = 0.0;
};
CampaignEstimate estimateCampaign(const std::vector<PaperRunSpec>& runs, double nsPerParticleStep);

// Reads DIR/runs/KEY/summary.json of a run; a result when the run is finished and its stored
// scene (DIR/runs/KEY/scene.toml) is the run's scene, otherwise nothing.
std::optional<PaperRunResult> readFinishedRun(const std::string& dir, const PaperRunSpec& spec);
PaperRunResult runResultFromJson(const PaperRunSpec& spec, const Json& summary);

struct CampaignOptions {
  std::string dir = "paper";
  int workers = 2;
  double nsPerParticleStep = 20.0;  // for the estimate of --dry-run and the progress lines
  bool progress = true;
  std::vector<std::string> only;  // run only the runs of these checks (all when empty)
  std::vector<PaperRunSpec> plan;  // the runs, in order; empty: paperCampaign()
};

// Runs every unfinished run of the plan (resuming killed ones from their checkpoints; a run whose
// folder holds another scene starts afresh), `workers` side by side, each single-threaded, and
// rewrites DIR/summary.json (the checks' verdicts over the finished runs) after each run.
// Returns the last summary, with `runs_run_now`: the runs this call ran or resumed.
Json runPaperCampaign(const CampaignOptions& options);

// The checks' verdicts over the runs finished in DIR, without running anything.
Json paperSummary(const std::string& dir, const std::vector<PaperRunSpec>& plan);

}  // namespace rheoband::coupling
