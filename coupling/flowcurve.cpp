#include "coupling/flowcurve.hpp"

#include <atomic>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <hdf5.h>
#include <omp.h>

#include "coupling/hdf5_output.hpp"
#include "coupling/particle_scene.hpp"
#include "coupling/shear_summary.hpp"
#include "coupling/steady_state.hpp"

namespace rheoband::coupling {

std::vector<double> flowCurveRates(const Scene& scene) {
  if (scene.has("shear.rate_min") || scene.has("shear.rate_max") || scene.has("shear.rate_count")) {
    if (scene.has("shear.rates")) {
      throw std::invalid_argument(
          "scene keys shear.rates and shear.rate_min/rate_max/rate_count are exclusive: give one");
    }
    const double lo = scene.real("shear.rate_min", above(0.0));
    const double hi = scene.real("shear.rate_max", above(0.0));
    if (!(hi > lo)) {
      throw std::invalid_argument(fmt::format(
          "scene key shear.rate_max = {} must be larger than shear.rate_min = {}", hi, lo));
    }
    const auto count = scene.integer("shear.rate_count", 8, closed(2, 1000));
    std::vector<double> rates;
    for (long long k = 0; k < count; ++k) {
      rates.push_back(lo * std::pow(hi / lo, static_cast<double>(k) / static_cast<double>(count - 1)));
    }
    return rates;
  }
  if (!scene.has("shear.rates")) {
    throw std::invalid_argument(
        "flowcurve needs scene key shear.rates (a list) or shear.rate_min, shear.rate_max, shear.rate_count");
  }
  return scene.realList("shear.rates", above(0.0));
}

namespace {

void writeTable(const std::string& path, const std::vector<std::string>& names,
                const std::vector<std::vector<double>>& columns) {
  Hdf5File file(path);
  const hid_t group = file.group("flow_curve");
  for (std::size_t k = 0; k < names.size(); ++k) writeDataset(group, names[k], columns[k]);
}

}  // namespace

Json runFlowCurve(const Scene& scene, const std::string& outDir, bool fresh) {
  const ParticleScene ps = readParticleScene(scene, true);
  const std::vector<double> rates = flowCurveRates(scene);
  const auto seeds = static_cast<std::size_t>(scene.integer("flowcurve.seeds", 1, closed(1, 100)));
  const int workers = static_cast<int>(scene.integer(
      "flowcurve.parallel", std::max(1, static_cast<int>(std::thread::hardware_concurrency())),
      closed(1, 256)));
  std::filesystem::create_directories(outDir);
  const std::string sceneText = scene.toToml();
  const std::size_t jobs = rates.size() * seeds;
  std::vector<Json> runs(jobs);
  std::vector<std::string> errors(jobs);
  std::atomic<std::size_t> next{0};
  std::mutex printLock;
  auto worker = [&]() {
    omp_set_num_threads(1);
    for (std::size_t job = next++; job < jobs; job = next++) {
      const std::size_t k = job / seeds, replica = job % seeds;
      try {
        const std::string dir = (std::filesystem::path(outDir) /
                                 (seeds == 1 ? fmt::format("rate_{:02d}", k)
                                             : fmt::format("rate_{:02d}_seed_{}", k, replica)))
                                    .string();
        std::filesystem::create_directories(dir);
        particle::SystemParams system = ps.system;
        system.seed = ps.system.seed + job;  // independent samples for the fit
        particle::ShearRunOptions o = shearOptions(ps, rates[k]);
        o.progress = false;
        o.scene = sceneText + fmt::format("\n# flow-curve run {} rate {}\n", job, rates[k]);
        o.h5mdPath = dir + "/shear.h5";
        o.checkpointPath = dir + "/checkpoint.bin";
        if (fresh) std::filesystem::remove(o.checkpointPath);
        const particle::ShearRunResult run = particle::runShear(system, ps.integrator, o);
        // steady state from the data: never earlier than the scene's transient strain
        const auto& stress = run.series["stress_xy"];
        const auto firstUser = static_cast<std::size_t>(run.stages.front().firstSample);
        const SteadyState steady = detectSteadyState(stress, firstUser);
        particle::StageResult stage = particle::summarizeWindow(
            run.series, steady.start, stress.size() - steady.start, ps.blocks, rates[k], system);
        stage.steps = run.steps;
        stage.wallSeconds = run.wallSeconds;
        stage.nsPerParticleStep = run.nsPerParticleStep;
        Json point = stageJson(stage);
        point["steady_start_strain"] = run.series.strain[steady.start];
        point["drift_sigma"] = steady.driftSigma;
        point["stationary"] = steady.stationary;
        point["seed"] = system.seed;
        writeJsonFile(dir, point);
        runs[job] = point;
        const std::lock_guard<std::mutex> lock(printLock);
        std::fprintf(stderr, "flowcurve: rate %.4g seed %llu  stress_xy %.5g +- %.2g  (%s, %.1f s)\n",
                     rates[k], static_cast<unsigned long long>(system.seed),
                     stage.means.at("stress_xy").mean, stage.means.at("stress_xy").sem,
                     steady.stationary ? "stationary" : "NOT stationary", run.wallSeconds);
      } catch (const std::exception& e) {
        errors[job] = e.what();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 0; w < std::min<int>(workers, static_cast<int>(jobs)); ++w) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  for (std::size_t job = 0; job < jobs; ++job) {
    if (!errors[job].empty()) {
      throw std::runtime_error(fmt::format("rate {}: {}", rates[job / seeds], errors[job]));
    }
  }
  // One point per rate. With several seeds: the mean over seeds (combineSeeds: small systems at
  // low rates scatter far more from seed to seed than their block errors say).
  std::vector<Json> points;
  double cpu = 0;
  for (std::size_t k = 0; k < rates.size(); ++k) {
    Json point = runs[k * seeds];
    if (seeds > 1) {
      for (auto& [key, value] : point.items()) {
        if (!value.is_object() || !value.contains("mean")) continue;
        std::vector<Json> perSeed;
        for (std::size_t r = 0; r < seeds; ++r) perSeed.push_back(runs[k * seeds + r][key]);
        const Json combined = combineSeeds(perSeed);
        if (!combined["mean"].is_null()) value = combined;
      }
      bool stationary = true;
      double wall = 0;
      Json seedList = Json::array();
      for (std::size_t r = 0; r < seeds; ++r) {
        stationary = stationary && runs[k * seeds + r]["stationary"].get<bool>();
        wall += runs[k * seeds + r]["wall_seconds"].get<double>();
        seedList.push_back(runs[k * seeds + r]["seed"]);
      }
      point["stationary"] = stationary;
      point["wall_seconds"] = wall;
      point["seeds"] = seedList;
    }
    cpu += point["wall_seconds"].get<double>();
    points.push_back(point);
  }
  Json summary;
  summary["command"] = "flowcurve";
  summary["seeds_per_rate"] = seeds;
  summary["points"] = points;
  summary["cpu_seconds"] = cpu;
  summary["scene"] = sceneText;
  std::vector<std::string> names = {"rate", "stress_xy", "stress_xy_sem", "stress_xy_virial",
                                    "stress_xy_virial_sem", "pressure", "pressure_sem",
                                    "energy_per_particle", "energy_per_particle_sem", "z", "z_sem"};
  std::vector<std::vector<double>> columns(names.size());
  for (const auto& p : points) {
    columns[0].push_back(p["rate"].get<double>());
    for (std::size_t c = 1; c < names.size(); c += 2) {
      const auto& v = p[names[c]];
      columns[c].push_back(v["mean"].is_null() ? NAN : v["mean"].get<double>());
      columns[c + 1].push_back(v["sem"].is_null() ? NAN : v["sem"].get<double>());
    }
  }
  writeTable((std::filesystem::path(outDir) / "flowcurve.h5").string(), names, columns);
  writeJsonFile(outDir, summary);
  return summary;
}

}  // namespace rheoband::coupling
