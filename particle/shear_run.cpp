#include "particle/shear_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "particle/checkpoint.hpp"
#include "particle/h5md_writer.hpp"
#include "particle/initial_state.hpp"
#include "particle/interrupt.hpp"
#include "particle/progress.hpp"

namespace rheoband::particle {

namespace {

using Clock = std::chrono::steady_clock;

constexpr double kMaxParticleSteps = 1e12;  // about 6 CPU hours at 20 ns per particle-step

long long stepsFor(double strain, double rate, double dt) {
  return static_cast<long long>(std::llround(strain / (rate * dt)));
}

std::vector<double> thermoValues(const Thermo& t) {
  return {t.stressXY(), t.stressXYVirial, t.stressXXVirial + t.stressXXKinetic,
          t.stressYYVirial + t.stressYYKinetic, t.pressure(), t.pressureVirial,
          t.energyPerParticle, t.z(), t.zRepulsive, t.zAttractive, t.granularTemperature};
}

// Mean and sem of mean(a)/mean(b) from the ratio of block means (keeps their correlation).
MeanSem blockRatio(const std::vector<double>& a, const std::vector<double>& b, std::size_t first,
                   std::size_t count, int blocks) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const std::size_t per = count / static_cast<std::size_t>(blocks);
  if (per == 0 || blocks < 2) return {kNaN, kNaN};
  const std::size_t start = first + count - per * static_cast<std::size_t>(blocks);
  std::vector<double> ratios;
  for (int k = 0; k < blocks; ++k) {
    double sa = 0, sb = 0;
    for (std::size_t i = 0; i < per; ++i) {
      sa += a[start + k * per + i];
      sb += b[start + k * per + i];
    }
    ratios.push_back(sa / sb);
  }
  return blockAverage(ratios, 0, blocks);
}

StageResult summarize(const TimeSeries& ts, std::size_t first, std::size_t count, int blocks,
                      double rate, double numberDensity, double meanDiameter) {
  StageResult r;
  r.rate = rate;
  r.firstSample = static_cast<long long>(first);
  r.samples = static_cast<long long>(count);
  std::vector<double> window;
  for (std::size_t k = 0; k < ts.names.size(); ++k) {
    window.assign(ts.values[k].begin() + static_cast<long>(first),
                  ts.values[k].begin() + static_cast<long>(first + count));
    r.means[ts.names[k]] = blockAverage(window, 0, blocks);
  }
  r.means["mu"] = blockRatio(ts["stress_xy"], ts["pressure"], first, count, blocks);
  const MeanSem p = r.means["pressure"];
  // inertial number I = rate d sqrt(rho / P), defined for P > 0 only
  const double inertial = p.mean > 0 ? rate * meanDiameter * std::sqrt(numberDensity / p.mean)
                                     : std::numeric_limits<double>::quiet_NaN();
  r.means["inertial_number"] = {inertial, 0.5 * inertial * p.sem / p.mean};
  return r;
}

}  // namespace

StageResult summarizeWindow(const TimeSeries& series, std::size_t first, std::size_t count,
                            int blocks, double rate, const SystemParams& system) {
  const double length = boxLength(system);
  return summarize(series, first, count, blocks, rate, static_cast<double>(system.n) / (length * length),
                   0.5 * (1.0 + system.sizeRatio));
}

long long protocolSteps(const std::vector<ShearStage>& stages, double dt) {
  long long total = 0;
  for (const auto& st : stages) {
    total += stepsFor(st.transientStrain, st.rate, dt) + std::max(1LL, stepsFor(st.measureStrain, st.rate, dt));
  }
  return total;
}

const std::vector<std::string>& thermoNames() {
  static const std::vector<std::string> names = {
      "stress_xy", "stress_xy_virial", "stress_xx", "stress_yy", "pressure", "pressure_virial",
      "energy_per_particle", "z", "z_rep", "z_att", "granular_temperature"};
  return names;
}

ParticleState byId(const ParticleState& s) {
  ParticleState out;
  out.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto k = static_cast<std::size_t>(s.id[i]);
    out.x[k] = s.x[i];
    out.y[k] = s.y[i];
    out.vx[k] = s.vx[i];
    out.vy[k] = s.vy[i];
    out.fx[k] = s.fx[i];
    out.fy[k] = s.fy[i];
    out.unwrapX[k] = s.unwrapX[i];
    out.unwrapY[k] = s.unwrapY[i];
    out.diameter[k] = s.diameter[i];
    out.species[k] = s.species[i];
    out.id[k] = s.id[i];
  }
  return out;
}

ShearRunResult runShear(const SystemParams& system, const IntegratorParams& integrator,
                        const ShearRunOptions& options) {
  validate(system, integrator);
  if (options.stages.empty()) throw std::invalid_argument("shear.rate: no shear stage given");
  for (const auto& st : options.stages) {
    if (!(st.rate > 0)) {
      throw std::invalid_argument(fmt::format("shear.rate = {} must be > 0", st.rate));
    }
  }
  // Refused up front: a stage of no steps, too few samples for the block analysis, or a run
  // beyond any budget (the step counts are computed in doubles: llround overflows first).
  double particleSteps = 0.0;
  for (const auto& st : options.stages) {
    const double transient = st.transientStrain / (st.rate * integrator.dt);
    const double measure = st.measureStrain / (st.rate * integrator.dt);
    if (!(measure >= 1.0)) {
      throw std::invalid_argument(fmt::format(
          "shear.measure_strain = {} at shear.rate = {} and integrator.dt = {} is {:.3g} steps: "
          "at least one step is needed",
          st.measureStrain, st.rate, integrator.dt, measure));
    }
    particleSteps += (transient + measure) * static_cast<double>(system.n);
    const double every = options.sampleEvery > 0 ? static_cast<double>(options.sampleEvery)
                                                 : std::max(1.0, std::floor(measure / 2000));
    const double samples = std::floor(measure / every);
    if (particleSteps <= kMaxParticleSteps && samples < 2.0 * options.blocks) {
      throw std::invalid_argument(fmt::format(
          "shear.measure_strain = {} gives {} samples (one every {} steps) for shear.blocks = {}: "
          "the block analysis needs at least {}; raise shear.measure_strain or lower "
          "shear.sample_every",
          st.measureStrain, samples, every, options.blocks, 2 * options.blocks));
    }
  }
  if (!(particleSteps <= kMaxParticleSteps)) {
    throw std::invalid_argument(fmt::format(
        "the run is {:.3g} particle-steps (system.n = {}, shear.rate = {}, integrator.dt = {}), "
        "about {:.3g} CPU hours at 20 ns per particle-step; at most {:g} are allowed",
        particleSteps, system.n, options.stages.front().rate, integrator.dt,
        particleSteps * 20e-9 / 3600, kMaxParticleSteps));
  }
  const auto start = Clock::now();
  ShearRunResult result;
  std::size_t stageIndex = 0;
  long long stageStart = 0;
  ParticleState initial;
  double strain = 0.0;
  long long step = 0;
  TimeSeries series;
  series.setNames(thermoNames());
  bool resumed = false;
  if (!options.checkpointPath.empty() && std::filesystem::exists(options.checkpointPath)) {
    Checkpoint c = readCheckpoint(options.checkpointPath);
    if (c.scene != options.scene) {
      throw std::invalid_argument(fmt::format(
          "checkpoint '{}' belongs to a different scene: use another --out or --fresh",
          options.checkpointPath));
    }
    // the file is intact and consistent (readCheckpoint); does it fit this run?
    auto unfit = [&](const std::string& why) {
      return std::invalid_argument(fmt::format(
          "checkpoint '{}' does not fit this scene ({}): delete it or rerun with --fresh",
          options.checkpointPath, why));
    };
    if (std::sscanf(c.stage.c_str(), "stage=%zu start=%lld", &stageIndex, &stageStart) != 2) {
      throw unfit("it has no stage");
    }
    if (stageIndex >= options.stages.size() || stageStart < 0 || stageStart > c.step) {
      throw unfit(fmt::format("stage {} starting at step {}", stageIndex, stageStart));
    }
    if (c.state.size() != static_cast<std::size_t>(system.n)) {
      throw unfit(fmt::format("{} particles where system.n = {}", c.state.size(), system.n));
    }
    if (c.series.names != thermoNames()) throw unfit("other sampled series");
    const double box = boxLength(system);
    for (std::size_t i = 0; i < c.state.size(); ++i) {
      if (std::abs(c.state.x[i] - 0.5 * box) > box || std::abs(c.state.y[i] - 0.5 * box) > box) {
        throw unfit(fmt::format("particle {} at ({}, {}) is outside the box of side {}",
                                c.state.id[i], c.state.x[i], c.state.y[i], box));
      }
    }
    initial = std::move(c.state);
    strain = c.strain;
    step = c.step;
    series = std::move(c.series);
    resumed = true;
  } else if (options.initialState != nullptr) {
    initial = *options.initialState;
  } else {
    initial = relaxedState(system, integrator);
  }
  Simulation sim(system, integrator, options.stages[stageIndex].rate, std::move(initial), strain,
                 step);
  if (!resumed) {
    if (options.initialState == nullptr) sim.setAffineVelocities();
    sim.computeForces(false);
  }
  result.resumed = resumed;

  const double length = boxLength(system);
  const double density = static_cast<double>(system.n) / (length * length);
  const double meanDiameter = 0.5 * (1.0 + system.sizeRatio);
  const double n = static_cast<double>(system.n);
  const long long stepsAtStart = sim.stepCount();
  auto lastCheckpoint = Clock::now();
  auto writeFiles = [&](bool withState) {
    if (options.h5mdPath.empty()) return;
    const ParticleState ordered = byId(sim.state());
    H5mdContent content{&series, withState ? &ordered : nullptr, &sim.box(), sim.stepCount(),
                        sim.time(), sim.rate(), options.scene};
    writeH5md(options.h5mdPath, content);
  };
  auto checkpoint = [&](std::size_t stage, long long begin) {
    if (options.checkpointPath.empty()) return;
    Checkpoint c{options.scene, fmt::format("stage={} start={}", stage, begin), sim.stepCount(),
                 sim.box().strain(), sim.rate(), sim.state(), series};
    writeCheckpoint(options.checkpointPath, c);
    writeFiles(false);
    lastCheckpoint = Clock::now();
  };

  if (options.onSteps) options.onSteps(sim.stepCount());
  // Results of stages finished before a resume are recomputed from the stored series.
  for (; stageIndex < options.stages.size(); ++stageIndex) {
    const ShearStage& st = options.stages[stageIndex];
    sim.setRate(st.rate);
    const long long transient = stepsFor(st.transientStrain, st.rate, integrator.dt);
    const long long measure = std::max(1LL, stepsFor(st.measureStrain, st.rate, integrator.dt));
    const long long total = transient + measure;
    const long long every =
        options.sampleEvery > 0 ? options.sampleEvery : std::max(1LL, measure / 2000);
    if (!resumed) stageStart = sim.stepCount();
    resumed = false;
    Progress progress(fmt::format("rate {:.3g}", st.rate), total, options.progress);
    try {
      while (sim.stepCount() - stageStart < total) {
        // up to the next step where something happens (a sample, the stage end, a checkpoint or
        // stop boundary): the ones before it on the engine's fast path
        const long long done = sim.stepCount() - stageStart;
        long long chunk = std::min(every - done % every, total - done);
        if (options.checkpointEverySteps > 0) {
          chunk = std::min(chunk, options.checkpointEverySteps -
                                      sim.stepCount() % options.checkpointEverySteps);
        }
        if (options.stopAfterSteps > 0) {
          chunk = std::min(chunk, options.stopAfterSteps - (sim.stepCount() - stepsAtStart));
        }
        chunk = std::max(chunk, 1LL);
        const long long local = done + chunk;  // after this chunk
        const bool measuring = local > transient;
        const bool sample = local % every == 0;
        sim.advance(chunk - 1);
        sim.step(sample);
        if (sample) {
          const Thermo t = sim.thermo();
          series.step.push_back(sim.stepCount());
          series.time.push_back(sim.time());
          series.strain.push_back(sim.box().strain());
          series.offset.push_back(sim.box().offset());
          const auto values = thermoValues(t);
          for (std::size_t k = 0; k < values.size(); ++k) series.values[k].push_back(values[k]);
          if (measuring && options.hook) options.hook(sim, stageIndex);
          progress.update(local, sim.box().strain(), t.stressXY());
          if (options.onSteps) options.onSteps(sim.stepCount());
        }
        const bool due =
            (options.checkpointEverySteps > 0 && sim.stepCount() % options.checkpointEverySteps == 0) ||
            std::chrono::duration<double>(Clock::now() - lastCheckpoint).count() >
                options.checkpointSeconds;
        if (due && !options.checkpointPath.empty()) checkpoint(stageIndex, stageStart);
        if (const int signal = interruptSignal(); signal != 0) {  // SIGINT or SIGTERM
          checkpoint(stageIndex, stageStart);
          throw Interrupted(signal, sim.stepCount());
        }
        if (options.stopAfterSteps > 0 && sim.stepCount() - stepsAtStart >= options.stopAfterSteps) {
          result.stopped = true;
          return result;
        }
      }
    } catch (const BlowUp& e) {
      try {
        writeFiles(true);
      } catch (const std::exception& w) {  // the blow-up is the news; the failed write a footnote
        throw std::runtime_error(fmt::format("{}; {}", e.what(), w.what()));
      }
      throw;
    }
    progress.finish();
    if (options.onSteps) options.onSteps(sim.stepCount());
  }

  // Stage summaries from the series: each stage's measurement window.
  std::size_t cursor = 0;
  long long stepCursor = 0;
  for (const auto& st : options.stages) {
    const long long transient = stepsFor(st.transientStrain, st.rate, integrator.dt);
    const long long measure = std::max(1LL, stepsFor(st.measureStrain, st.rate, integrator.dt));
    const long long stageBegin = stepCursor;
    const long long measureBegin = stageBegin + transient;
    const long long stageEnd = measureBegin + measure;
    while (cursor < series.size() && series.step[cursor] <= measureBegin) ++cursor;
    const std::size_t first = cursor;
    while (cursor < series.size() && series.step[cursor] <= stageEnd) ++cursor;
    StageResult r = summarize(series, first, cursor - first, options.blocks, st.rate, density,
                              meanDiameter);
    r.steps = transient + measure;
    result.stages.push_back(std::move(r));
    stepCursor = stageEnd;
  }
  const double wall = std::chrono::duration<double>(Clock::now() - start).count();
  const long long stepsThisProcess = sim.stepCount() - stepsAtStart;
  result.wallSeconds = wall;
  result.steps = sim.stepCount();
  result.nsPerParticleStep =
      stepsThisProcess > 0 ? wall * 1e9 / (static_cast<double>(stepsThisProcess) * n) : 0.0;
  for (auto& r : result.stages) {
    r.nsPerParticleStep = result.nsPerParticleStep;
    r.wallSeconds = wall * static_cast<double>(r.steps) / static_cast<double>(std::max(1LL, result.steps));
  }
  result.finalState = byId(sim.state());
  result.series = series;
  writeFiles(true);
  if (!options.checkpointPath.empty()) std::filesystem::remove(options.checkpointPath);
  return result;
}

}  // namespace rheoband::particle
