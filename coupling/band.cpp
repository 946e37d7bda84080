#include "coupling/band.hpp"

#include <atomic>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>
#include <hdf5.h>
#include <omp.h>

#include "coupling/band_fraction.hpp"
#include "coupling/particle_scene.hpp"
#include "coupling/hdf5_output.hpp"
#include "coupling/shear_summary.hpp"
#include "particle/observables/band_analysis.hpp"
#include "particle/observables/band_density.hpp"
#include "particle/observables/cavity_profile.hpp"
#include "particle/observables/flow_profiles.hpp"
#include "particle/progress.hpp"
#include "particle/threads.hpp"

namespace rheoband::coupling {

namespace {

struct BandScene {
  ParticleScene particles;
  std::vector<double> rates;
  bool ramp = false;
  std::size_t seeds = 1;  // independent runs per rate (or ramp), seeds system.seed, +1, ...
  int bins = 0;
  double windowStrain = 1.0;
  int cavityEvery = 10;  // profile samples per cavity sample (0: none)
  double cavityProbe = 0.5;
};

BandScene readBandScene(const Scene& scene) {
  BandScene b;
  b.particles = readParticleScene(scene, true);
  auto& ps = b.particles;
  ps.system.n = scene.integer("band.n", ps.system.n, closed(2, 2e8));
  if (scene.has("ramp.rates")) {
    if (scene.has("band.rates")) {
      throw std::invalid_argument("scene keys band.rates and ramp.rates are exclusive: give one");
    }
    b.rates = scene.realList("ramp.rates", above(0.0));
    b.ramp = true;
    const double perRate = scene.real("ramp.strain_per_rate", 20.0, above(0.0));
    ps.transientStrain = 0.0;
    ps.measureStrain = perRate;
  } else {
    b.rates = scene.has("band.rates") ? scene.realList("band.rates", above(0.0)) : ps.rates;
    ps.transientStrain = scene.real("band.transient_strain", ps.transientStrain, atLeast(0.0));
    ps.measureStrain = scene.real("band.measure_strain", ps.measureStrain, above(0.0));
  }
  const double length = particle::boxLength(ps.system);
  // default: bins of about two small diameters, at least 10
  b.bins = static_cast<int>(scene.integer("band.bins", std::max(10, static_cast<int>(length / 2.0)),
                                          closed(4, 100000)));
  b.windowStrain = scene.real("band.window_strain", 1.0, above(0.0));
  b.seeds = static_cast<std::size_t>(scene.integer("band.seeds", 1, closed(1, 100)));
  b.cavityEvery = static_cast<int>(scene.integer("band.cavity_every", 10, closed(0, 1000000)));
  b.cavityProbe = scene.real("band.cavity_probe", 0.5, halfOpen(0.0, 5.0));
  particle::validate(ps.system, ps.integrator);
  return b;
}

// Per-particle shear stress W_i with sum W_i = area * sigma_xy, normal stress N_i with
// sum N_i = area * (-sigma_yy) (both virial + kinetic, docs/model.md), and z_i.
void perParticle(const particle::Simulation& sim, std::vector<double>& stress, std::vector<double>& normal,
                 std::vector<double>& contacts) {
  const auto& s = sim.state();
  const auto& sums = sim.pairSums();
  const double half = 0.5 * sim.box().length();
  stress.resize(s.size());
  normal.resize(s.size());
  contacts.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double cx = s.vx[i] - sim.rate() * (s.y[i] - half);
    stress[i] = -0.5 * (sums.virialXY[i] + sums.virialYX[i]) - cx * s.vy[i];
    normal[i] = sums.virialYY[i] + s.vy[i] * s.vy[i];
    contacts[i] = 2.0 * (sums.repulsive[i] + sums.attractive[i]);
  }
}

void writeProfiles(const std::string& path, const std::vector<particle::FlowProfilesResult>& profiles,
                   const std::vector<particle::BandResult>& bands, const std::vector<double>& rates,
                   double length) {
  Hdf5File file(path);
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    const hid_t g = file.group(fmt::format("rate_{:02d}", k));
    const auto& p = profiles[k];
    writeDataset(g, "rate", {rates[k]});
    writeDataset(g, "y", p.y);
    writeDataset(g, "vx", p.vx);
    writeDataset(g, "vx_sem", p.vxSem);
    writeDataset(g, "local_rate", p.localRate);
    writeDataset(g, "local_rate_sem", p.localRateSem);
    writeDataset(g, "density", p.density);
    writeDataset(g, "area_fraction", p.areaFraction);
    writeDataset(g, "stress_xy", p.stressXy);
    writeDataset(g, "normal_stress", p.normalStress);
    writeDataset(g, "z", p.z);
    if (p.hasCavities) writeDataset(g, "cavity_fraction", p.cavityFraction);
    writeDataset(g, "band_centre_time", bands[k].time);
    writeDataset(g, "band_centre", bands[k].centre);
    writeDataset(g, "centred_y", bands[k].centredY);
    writeDataset(g, "centred_local_rate", bands[k].centredRate);
    writeDataset(g, "centred_local_rate_sem", bands[k].centredRateSem);
    // per unit-strain window: its strain at the end and its centred local-rate profile (the
    // profiles the threshold fraction and its bootstrap use), to follow the band over strain
    std::vector<double> strainEnd;
    for (const auto& w : p.windows) strainEnd.push_back(w.strainEnd);
    writeDataset(g, "window_strain_end", strainEnd);
    if (!p.windows.empty()) writeDataset2d(g, "centred_window_local_rate", centredWindowProfiles(p, bands[k], length));
  }
}

}  // namespace

Json runBand(const Scene& scene, const std::string& outDir, bool fresh) {
  const BandScene bs = readBandScene(scene);
  const auto& ps = bs.particles;
  std::filesystem::create_directories(outDir);
  const std::string sceneText = scene.toToml();
  // run r: seed index r / runsPerSeed; its rate (or the ramp) r % runsPerSeed. Point k of
  // seed index s and rate index i: k = s * rates + i.
  const std::size_t runsPerSeed = bs.ramp ? 1 : bs.rates.size();
  const std::size_t runs = runsPerSeed * bs.seeds;
  const std::size_t profilesCount = bs.rates.size() * bs.seeds;
  std::vector<particle::FlowProfilesResult> profiles(profilesCount);
  std::vector<particle::BandResult> bands(profilesCount);
  std::vector<Json> points(profilesCount);
  std::vector<std::string> errors(runs);
  std::atomic<std::size_t> next{0};
  const double length = particle::boxLength(ps.system);
  const int workers = static_cast<int>(scene.integer(
      "band.parallel", std::max(1, static_cast<int>(std::thread::hardware_concurrency())), closed(1, 256)));
  const int threadsPerRun = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) /
                                            std::min<int>(workers, static_cast<int>(runs)));
  // one progress line for all runs: every tenth of their steps or 30 s, with an ETA
  std::vector<long long> totals;
  for (std::size_t r = 0; r < runs; ++r) {
    std::vector<particle::ShearStage> stages;
    if (bs.ramp) {
      for (double rate : bs.rates) stages.push_back({rate, 0.0, ps.measureStrain});
    } else {
      stages = shearOptions(ps, bs.rates[r % runsPerSeed]).stages;
    }
    totals.push_back(particle::protocolSteps(stages, ps.integrator.dt));
  }
  particle::EnsembleProgress progress(fmt::format("band: {} runs of N = {}", runs, ps.system.n), totals,
                                      ps.progress);
  auto work = [&]() {
    omp_set_num_threads(threadsPerRun);
    // the threads the engine really uses (fewer than threadsPerRun for small N: particle/threads.hpp)
    const int engineThreads = particle::engineThreads(static_cast<std::size_t>(ps.system.n));
    for (std::size_t r = next++; r < runs; r = next++) {
      try {
        const std::string dir = (std::filesystem::path(outDir) / fmt::format("run_{:02d}", r)).string();
        std::filesystem::create_directories(dir);
        const std::size_t seedIndex = r / runsPerSeed, rateIndex = r % runsPerSeed;
        particle::SystemParams system = ps.system;
        system.seed += static_cast<std::uint64_t>(seedIndex);
        particle::ShearRunOptions o = shearOptions(ps, bs.rates[rateIndex]);
        if (bs.ramp) {
          o.stages.clear();
          for (double rate : bs.rates) o.stages.push_back({rate, 0.0, ps.measureStrain});
        }
        o.progress = false;  // the ensemble's progress lines instead
        o.onSteps = [&progress, r](long long steps) { progress.update(r, steps); };
        o.scene = sceneText + fmt::format("\n# band run {}\n", r);
        o.h5mdPath = dir + "/shear.h5";
        o.checkpointPath = dir + "/checkpoint.bin";
        if (fresh) std::filesystem::remove(o.checkpointPath);
        std::vector<particle::FlowProfiles> local;
        for (double rate : bs.ramp ? bs.rates : std::vector<double>{bs.rates[rateIndex]}) {
          local.emplace_back(particle::FlowProfileOptions{bs.bins, rate, bs.windowStrain});
        }
        std::vector<double> stress, normal, contacts;
        const particle::CavityProfile cavities({bs.bins, bs.cavityProbe, 0.1});
        long long hookCalls = 0;
        o.hook = [&](const particle::Simulation& sim, std::size_t stage) {
          perParticle(sim, stress, normal, contacts);
          // cavities are costly (a lattice of 0.1 over the cell): every cavityEvery-th sample
          std::vector<double> cavity;
          if (bs.cavityEvery > 0 && hookCalls++ % bs.cavityEvery == 0) {
            cavity = cavities.sample(sim.state(), sim.box()).fraction;
          }
          local[stage].sample(sim.state(), sim.box(), sim.time(),
                              {&stress, &contacts, &normal, cavity.empty() ? nullptr : &cavity});
        };
        const particle::ShearRunResult run = particle::runShear(system, ps.integrator, o);
        if (run.stopped) throw std::runtime_error("run stopped");
        for (std::size_t s = 0; s < local.size(); ++s) {
          local[s].closeWindow();
          const std::size_t k = seedIndex * bs.rates.size() + (bs.ramp ? s : rateIndex);
          profiles[k] = local[s].result();
          particle::BandAnalysis analysis;
          analysis.addWindows(profiles[k], length);
          bands[k] = analysis.result();
          Json point = stageJson(run.stages[s]);
          point["seed"] = system.seed;
          point["band"] = bandFitJson(bands[k].centredFit);
          point["band"]["banded_window_fraction"] = bands[k].bandedFraction;
          point["band"]["windows"] = bands[k].fits.size();
          std::vector<Json> centres;
          for (std::size_t w = 0; w < bands[k].centre.size(); ++w) {
            centres.push_back({{"time", bands[k].time[w]}, {"centre", bands[k].centre[w]},
                               {"banded", bands[k].fits[w].banded}});
          }
          point["band"]["centre_series"] = centres;
          // model-free fraction (coupling/band_fraction.hpp): for interfaces too wide for the fit
          const auto centredWindows = centredWindowProfiles(profiles[k], bands[k], length);
          const ThresholdFraction tf = thresholdFraction(centredWindows, length);
          // the same measure on each window alone (noisier), to see whether the band still evolves
          std::vector<Json> windowSeries;
          for (std::size_t w = 0; w < centredWindows.size(); ++w) {
            double f = 0, lo = 0, hi = 0;
            thresholdFractionOfProfile(centredWindows[w], length, ThresholdOptions{}, f, lo, hi);
            windowSeries.push_back({{"strain_end", profiles[k].windows[w].strainEnd},
                                    {"fraction_high", f}, {"rate_low", lo}, {"rate_high", hi}});
          }
          point["band_threshold"] = {{"banded", tf.banded},
                                     {"fraction_high", meanSem(tf.fraction, tf.fractionSem)},
                                     {"rate_low", meanSem(tf.gLow, tf.gLowSem)},
                                     {"rate_high", meanSem(tf.gHigh, tf.gHighSem)},
                                     {"windows", tf.windows},
                                     {"resamples", tf.resamples},
                                     {"window_series", windowSeries}};
          // plateau densities of the two bands over the same centred windows, and their trend
          const auto centredArea =
              centredWindowProfiles(profiles[k], bands[k], length, &particle::ProfileWindow::areaFraction);
          const auto centredNormal =
              centredWindowProfiles(profiles[k], bands[k], length, &particle::ProfileWindow::normalStress);
          const auto centredCavity =
              centredWindowProfiles(profiles[k], bands[k], length, &particle::ProfileWindow::cavityFraction);
          particle::BandDensities densities;
          for (std::size_t w = 0; w < centredWindows.size(); ++w) {
            particle::BandWindowExtras extras{centredNormal[w], {}};
            if (profiles[k].windows[w].cavitySamples > 0) extras.cavityFraction = centredCavity[w];
            densities.addWindow(profiles[k].windows[w].strainEnd, centredWindows[w], centredArea[w], extras);
          }
          point["band_density"] = bandDensityJson(densities.result());
          point["profile"] = {{"y", bands[k].centredY},
                              {"local_rate", bands[k].centredRate},
                              {"local_rate_sem", bands[k].centredRateSem}};
          point["cpu_seconds"] = run.wallSeconds * engineThreads;
          point["threads"] = engineThreads;
          points[k] = point;
        }
      } catch (const std::exception& e) {
        errors[r] = e.what();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 0; w < std::min<int>(workers, static_cast<int>(runs)); ++w) pool.emplace_back(work);
  for (auto& t : pool) t.join();
  for (std::size_t r = 0; r < runs; ++r) {
    if (!errors[r].empty()) throw std::runtime_error(fmt::format("band run {}: {}", r, errors[r]));
  }
  std::vector<double> pointRates;
  for (std::size_t seed = 0; seed < bs.seeds; ++seed) {
    pointRates.insert(pointRates.end(), bs.rates.begin(), bs.rates.end());
  }
  writeProfiles((std::filesystem::path(outDir) / "band.h5").string(), profiles, bands, pointRates, length);
  Json summary;
  summary["command"] = "band";
  summary["n"] = ps.system.n;
  summary["height"] = length;
  summary["ramp"] = bs.ramp;
  summary["seeds_per_rate"] = bs.seeds;
  summary["points"] = points;
  double cpu = 0;  // a ramp's stages share their run's time: count it once per seed
  for (std::size_t k = 0; k < points.size(); k += bs.ramp ? bs.rates.size() : 1) {
    cpu += points[k].value("cpu_seconds", 0.0);
  }
  summary["cpu_seconds"] = cpu;
  summary["scene"] = sceneText;
  writeJsonFile(outDir, summary);
  return summary;
}

}  // namespace rheoband::coupling
