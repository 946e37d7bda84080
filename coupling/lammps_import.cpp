#include "coupling/lammps_import.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "coupling/band.hpp"
#include "coupling/output_folder.hpp"
#include "coupling/shear_summary.hpp"
#include "particle/observables/lammps_dump_reader.hpp"

namespace rheoband::coupling {

namespace {

namespace fs = std::filesystem;

std::string inDir(const std::string& dir, const std::string& name) { return (fs::path(dir) / name).string(); }

// Strain at the start of each stage, accumulated as the engine's box does (rate dt per step).
std::vector<double> stageStartStrains(const LammpsExport& plan) {
  std::vector<double> start;
  double strain = 0;
  const double dt = plan.band.particles.integrator.dt;
  for (const auto& st : plan.stages) {
    start.push_back(strain);
    strain += static_cast<double>(st.transientSteps + st.measureSteps) * st.rate * dt;
  }
  return start;
}

Json numbers(const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? Json(x) : Json(nullptr));
  return a;
}

}  // namespace

particle::ShearRunResult readLammpsSeries(const LammpsExport& plan, const std::string& dir) {
  const auto& names = particle::thermoNames();
  const double dt = plan.band.particles.integrator.dt;
  const auto startStrain = stageStartStrains(plan);
  particle::ShearRunResult run;
  run.series.setNames(names);
  long long stageBegin = 0;
  for (std::size_t k = 0; k < plan.stages.size(); ++k) {
    const auto& st = plan.stages[k];
    const std::string path = inDir(dir, st.seriesFile);
    std::ifstream in(path);
    if (!in) {
      throw std::invalid_argument(fmt::format(
          "import lammps: '{}' is missing: run `lmp -in {}` in '{}' first", path, kLammpsInput, dir));
    }
    const long long total = st.transientSteps + st.measureSteps;
    long long expected = st.sampleEvery;  // the engine samples at multiples of the interval, not at 0
    std::string line;
    std::size_t lineNumber = 0;
    while (std::getline(in, line)) {
      ++lineNumber;
      if (line.empty() || line[0] == '#') continue;
      std::istringstream row(line);
      long long step = 0;
      row >> step;
      std::vector<double> values(names.size());
      for (auto& v : values) row >> v;
      std::string extra;
      if (!row || (row >> extra)) {
        throw std::invalid_argument(fmt::format("import lammps: {} line {}: expected a step and {} numbers, found '{}'",
                                                path, lineNumber, names.size(), line));
      }
      if (step == 0) continue;  // LAMMPS also samples the start
      if (step != expected || step > total) {
        throw std::invalid_argument(fmt::format("import lammps: {} line {}: step {} where step {} was expected",
                                                path, lineNumber, step, expected));
      }
      expected += st.sampleEvery;
      run.series.step.push_back(stageBegin + step);
      run.series.time.push_back(static_cast<double>(stageBegin + step) * dt);
      const double strain = startStrain[k] + static_cast<double>(step) * st.rate * dt;
      run.series.strain.push_back(strain);
      run.series.offset.push_back(strain * plan.length);
      for (std::size_t c = 0; c < values.size(); ++c) run.series.values[c].push_back(values[c]);
    }
    const long long last = expected - st.sampleEvery;
    if (last + st.sampleEvery <= total) {
      throw std::invalid_argument(fmt::format(
          "import lammps: {} ends at step {} of {}: the LAMMPS run is incomplete", path, last, total));
    }
    stageBegin += total;
  }
  // each stage's measurement window, as runShear summarizes it
  std::size_t cursor = 0;
  long long stepCursor = 0;
  for (const auto& st : plan.stages) {
    const long long measureBegin = stepCursor + st.transientSteps;
    const long long stageEnd = measureBegin + st.measureSteps;
    while (cursor < run.series.size() && run.series.step[cursor] <= measureBegin) ++cursor;
    const std::size_t first = cursor;
    while (cursor < run.series.size() && run.series.step[cursor] <= stageEnd) ++cursor;
    particle::StageResult r = particle::summarizeWindow(run.series, first, cursor - first,
                                                        plan.band.particles.blocks, st.rate,
                                                        plan.band.particles.system);
    r.steps = st.transientSteps + st.measureSteps;
    run.stages.push_back(std::move(r));
    stepCursor = stageEnd;
  }
  run.steps = stepCursor;
  return run;
}

particle::FlowProfilesResult readLammpsProfiles(const LammpsExport& plan, const std::string& dir,
                                                std::size_t stage) {
  const auto& st = plan.stages.at(stage);
  const std::string path = inDir(dir, st.dumpFile);
  if (!fs::exists(path)) {
    throw std::invalid_argument(fmt::format(
        "import lammps: '{}' is missing: run `lmp -in {}` in '{}' first", path, kLammpsInput, dir));
  }
  particle::LammpsReadOptions options;
  options.rate = st.rate;
  const auto frames = particle::readLammpsDump(path, options);
  const double dt = plan.band.particles.integrator.dt;
  const double startStrain = stageStartStrains(plan)[stage];
  long long stageBegin = 0;
  for (std::size_t k = 0; k < stage; ++k) stageBegin += plan.stages[k].transientSteps + plan.stages[k].measureSteps;
  particle::FlowProfiles profiles({plan.band.bins, st.rate, plan.band.windowStrain});
  long long lastStep = -1;
  for (auto f : frames) {  // a copy: the box strain is set below
    if (f.state.size() != static_cast<std::size_t>(plan.band.particles.system.n) ||
        std::abs(f.box.length() - plan.length) > 1e-9 * plan.length) {
      throw std::invalid_argument(fmt::format("import lammps: {} timestep {}: {} atoms in a cell of side {}, "
                                              "where the export has {} in {}",
                                              path, f.timestep, f.state.size(), f.box.length(),
                                              plan.band.particles.system.n, plan.length));
    }
    // the engine's hook sees the measurement samples only
    if (f.timestep <= st.transientSteps) continue;
    // the tilt flips by a box length; the strain of the frame is the continuous one it stands for
    const double expected = startStrain + static_cast<double>(f.timestep) * st.rate * dt;
    const double tiltStrain = f.tiltXy / plan.length;
    f.box.setStrain(tiltStrain + std::round(expected - tiltStrain));
    profiles.sample(f.state, f.box, static_cast<double>(stageBegin + f.timestep) * dt);
    lastStep = f.timestep;
  }
  const long long total = st.transientSteps + st.measureSteps;
  if (lastStep + st.dumpEvery <= total) {
    throw std::invalid_argument(fmt::format(
        "import lammps: {} ends at timestep {} of {}: the LAMMPS run is incomplete", path, lastStep, total));
  }
  profiles.closeWindow();
  return profiles.result();
}

LammpsTiming readLammpsTiming(const std::string& logPath) {
  LammpsTiming t;
  std::ifstream in(logPath);
  std::string line;
  while (std::getline(in, line)) {
    // "Loop time of 1.234 on 2 procs for 1000 steps with 1000 atoms"
    double seconds = 0;
    int procs = 0;
    long long steps = 0;
    if (std::sscanf(line.c_str(), "Loop time of %lf on %d procs for %lld steps", &seconds, &procs, &steps) == 3) {
      t.loopSeconds += seconds;
      t.processes = procs;
      t.steps += steps;
    }
  }
  return t;
}

Json importLammps(const std::string& dir) {
  const std::string planPath = inDir(dir, kLammpsPlan);
  if (!fs::exists(planPath)) {
    throw std::invalid_argument(fmt::format(
        "import lammps: '{}' has no {}: give the folder of `rheoband export lammps`", dir, kLammpsPlan));
  }
  const LammpsExport plan = lammpsExportFromJson(readJsonFile(planPath), planPath);
  const auto& ps = plan.band.particles;
  particle::ShearRunResult run = readLammpsSeries(plan, dir);
  const LammpsTiming timing = readLammpsTiming(inDir(dir, "log.lammps"));
  const double n = static_cast<double>(ps.system.n);
  run.wallSeconds = timing.loopSeconds;
  run.nsPerParticleStep = timing.steps > 0 ? timing.loopSeconds * 1e9 / (static_cast<double>(timing.steps) * n) : 0.0;
  for (auto& s : run.stages) {
    s.wallSeconds = run.wallSeconds * static_cast<double>(s.steps) / static_cast<double>(std::max(1LL, run.steps));
    s.nsPerParticleStep = run.nsPerParticleStep;
  }
  Json summary;
  summary["command"] = "import lammps";
  summary["engine"] = "lammps";
  if (plan.stages.size() == 1) {
    summary.update(stageJson(run.stages.front()));
    summary["steady"] = steadyJson(steadyWindow(run, ps.blocks, plan.stages.front().rate, ps.system));
    summary["steps"] = run.steps;
    summary["wall_seconds"] = run.wallSeconds;
    summary["ns_per_particle_step"] = run.nsPerParticleStep;
  }
  summary["lammps_processes"] = timing.processes;
  summary["n"] = ps.system.n;
  summary["height"] = plan.length;
  summary["ramp"] = plan.band.ramp;
  summary["seeds_per_rate"] = 1;
  Json points = Json::array();
  for (std::size_t k = 0; k < plan.stages.size(); ++k) {
    const auto profiles = readLammpsProfiles(plan, dir, k);
    particle::BandAnalysis analysis;
    analysis.addWindows(profiles, plan.length);
    const particle::BandResult bands = analysis.result();
    Json point = stageJson(run.stages[k]);
    point["seed"] = ps.system.seed;
    point.update(bandObservablesJson(profiles, bands, plan.length));
    point["profiles"] = {{"y", numbers(profiles.y)},
                         {"vx", numbers(profiles.vx)},
                         {"vx_sem", numbers(profiles.vxSem)},
                         {"local_rate", numbers(profiles.localRate)},
                         {"local_rate_sem", numbers(profiles.localRateSem)},
                         {"density", numbers(profiles.density)},
                         {"area_fraction", numbers(profiles.areaFraction)},
                         {"windows", profiles.windows.size()}};
    point["cpu_seconds"] = run.stages[k].wallSeconds * std::max(1, timing.processes);
    points.push_back(point);
  }
  summary["points"] = points;
  summary["cpu_seconds"] = run.wallSeconds * std::max(1, timing.processes);
  summary["scene"] = plan.sceneText;
  return summary;
}

void writeLammpsImport(const std::string& dir, const std::string& out) {
  OutputFolder folder(out, {"summary.json"}, {inDir(dir, kLammpsPlan)});
  const Json summary = importLammps(dir);
  folder.writeJson("summary.json", summary);
  folder.commit();
}

}  // namespace rheoband::coupling
