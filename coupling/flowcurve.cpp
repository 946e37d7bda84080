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
#include "coupling/mpi_ensemble.hpp"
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

std::vector<SweepPoint> runSweep(const ParticleScene& ps, const std::vector<SweepRun>& runs,
                                 int workers, const std::string& sceneText, bool fresh,
                                 const std::string& command) {
  const std::size_t jobs = runs.size();
  std::vector<SweepPoint> points(jobs);
  std::vector<std::string> errors(jobs);
  // this process's share of the runs: all of them, or under MPI those of its rank
  std::vector<std::size_t> mine;
  for (std::size_t job = 0; job < jobs; ++job) {
    if (ensemble::runsJob(job)) mine.push_back(job);
  }
  std::atomic<std::size_t> next{0};
  std::mutex printLock;
  auto worker = [&]() {
    omp_set_num_threads(1);
    for (std::size_t k = next++; k < mine.size(); k = next++) {
      const std::size_t job = mine[k];
      const SweepRun& spec = runs[job];
      try {
        std::filesystem::create_directories(spec.dir);
        particle::SystemParams system = ps.system;
        system.phi = spec.phi;
        system.seed = spec.seed;
        particle::ShearRunOptions o = shearOptions(ps, spec.rate);
        o.progress = false;
        o.scene = sceneText + spec.sceneNote;
        o.h5mdPath = spec.dir + "/shear.h5";
        o.checkpointPath = spec.dir + "/checkpoint.bin";
        if (fresh) std::filesystem::remove(o.checkpointPath);
        const particle::ShearRunResult run = particle::runShear(system, ps.integrator, o);
        // steady state from the data: never earlier than the scene's transient strain
        SweepPoint point{steadyWindow(run, ps.blocks, spec.rate, system), system.seed};
        Json runSummary = sweepPointJson(point);
        if (ensemble::ranks() > 1) runSummary["rank"] = ensemble::rank();
        writeJsonFile(spec.dir, runSummary);
        const auto& stress = point.window.stage.means.at("stress_xy");
        const bool stationary = point.window.judgement.stationary;
        points[job] = std::move(point);
        const std::lock_guard<std::mutex> lock(printLock);
        std::fprintf(stderr, "%s: %s seed %llu  stress_xy %.5g +- %.2g  (%s, %.1f s)\n",
                     command.c_str(), spec.name.c_str(),
                     static_cast<unsigned long long>(system.seed), stress.mean, stress.sem,
                     stationary ? "stationary" : "NOT stationary", run.wallSeconds);
      } catch (const std::exception& e) {
        errors[job] = e.what();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int w = 0; w < std::min<int>(workers, static_cast<int>(mine.size())); ++w) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  ensemble::gatherSweep(points, errors);  // rank 0 gets every rank's points and errors
  if (!ensemble::isOutputRank()) return points;  // rank 0 reports and writes
  for (std::size_t job = 0; job < jobs; ++job) {
    if (!errors[job].empty()) {
      throw std::runtime_error(fmt::format("{}: {}", runs[job].name, errors[job]));
    }
  }
  return points;
}

Json sweepPointJson(const SweepPoint& point) {
  Json j = steadyJson(point.window);
  j["seed"] = point.seed;
  return j;
}

Json combineSeedPoints(const std::vector<Json>& seeds) {
  Json point = seeds.front();
  if (seeds.size() == 1) return point;
  for (auto& [key, value] : point.items()) {
    if (!value.is_object() || !value.contains("mean")) continue;
    std::vector<Json> perSeed;
    for (const Json& s : seeds) perSeed.push_back(s[key]);
    const Json combined = combineSeeds(perSeed);
    if (!combined["mean"].is_null()) value = combined;
  }
  bool stationary = true;
  double wall = 0;
  Json seedList = Json::array();
  for (const Json& s : seeds) {
    stationary = stationary && s["stationary"].get<bool>();
    wall += s["wall_seconds"].get<double>();
    seedList.push_back(s["seed"]);
  }
  point["stationary"] = stationary;
  point["wall_seconds"] = wall;
  point["seeds"] = seedList;
  return point;
}

int sweepWorkers(const Scene& scene) {
  return static_cast<int>(scene.integer(
      "flowcurve.parallel", std::max(1, static_cast<int>(std::thread::hardware_concurrency())),
      closed(1, 256)));
}

Json runFlowCurve(const Scene& scene, const std::string& outDir, bool fresh) {
  const ParticleScene ps = readParticleScene(scene, true);
  const std::vector<double> rates = flowCurveRates(scene);
  const auto seeds = static_cast<std::size_t>(scene.integer("flowcurve.seeds", 1, closed(1, 100)));
  const int workers = sweepWorkers(scene);
  std::filesystem::create_directories(outDir);
  const std::string sceneText = scene.toToml();
  std::vector<SweepRun> runs;
  for (std::size_t job = 0; job < rates.size() * seeds; ++job) {
    const std::size_t k = job / seeds, replica = job % seeds;
    SweepRun r;
    r.phi = ps.system.phi;
    r.rate = rates[k];
    r.seed = ps.system.seed + job;  // independent samples for the fit
    r.dir = (std::filesystem::path(outDir) /
             (seeds == 1 ? fmt::format("rate_{:02d}", k) : fmt::format("rate_{:02d}_seed_{}", k, replica)))
                .string();
    r.sceneNote = fmt::format("\n# flow-curve run {} rate {}\n", job, rates[k]);
    r.name = fmt::format("rate {}", rates[k]);
    runs.push_back(r);
  }
  const std::vector<SweepPoint> swept = runSweep(ps, runs, workers, sceneText, fresh, "flowcurve");
  if (!ensemble::isOutputRank()) return Json{{"points", Json::array()}};  // rank 0 writes the files
  // One point per rate. With several seeds: the mean over seeds (combineSeeds: small systems at
  // low rates scatter far more from seed to seed than their block errors say).
  std::vector<Json> points;
  double cpu = 0;
  for (std::size_t k = 0; k < rates.size(); ++k) {
    std::vector<Json> perSeed;
    for (std::size_t r = 0; r < seeds; ++r) perSeed.push_back(sweepPointJson(swept[k * seeds + r]));
    Json point = combineSeedPoints(perSeed);
    cpu += point["wall_seconds"].get<double>();
    points.push_back(point);
  }
  Json summary;
  summary["command"] = "flowcurve";
  summary["seeds_per_rate"] = seeds;
  summary["points"] = points;
  summary["cpu_seconds"] = cpu;
  if (ensemble::ranks() > 1) {
    summary["mpi_ranks"] = ensemble::ranks();
    summary["run_ranks"] = ensemble::jobRanks(runs.size());
  }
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
