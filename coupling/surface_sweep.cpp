#include "coupling/surface_sweep.hpp"

#include <filesystem>
#include <stdexcept>

#include <fmt/format.h>

#include "coupling/flowcurve.hpp"
#include "coupling/mpi_ensemble.hpp"
#include "coupling/particle_scene.hpp"

namespace rheoband::coupling {

namespace {

std::string listText(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t k = 0; k < v.size(); ++k) s += fmt::format("{}{:g}", k == 0 ? "" : ", ", v[k]);
  return s + "]";
}

void requireIncreasing(const std::vector<double>& v, const char* key) {
  if (v.size() < 2) {
    throw std::invalid_argument(fmt::format(
        "scene key {} = {} must hold at least 2 values (increasing) for a surface", key, listText(v)));
  }
  for (std::size_t k = 1; k < v.size(); ++k) {
    if (!(v[k] > v[k - 1])) {
      throw std::invalid_argument(fmt::format("scene key {} = {} must be increasing ({:g} follows {:g})",
                                              key, listText(v), v[k], v[k - 1]));
    }
  }
}

}  // namespace

SurfaceGrid readSurfaceGrid(const Scene& scene) {
  SurfaceGrid g;
  if (!scene.has("surface.phis")) {
    throw std::invalid_argument(
        "surface needs scene key surface.phis (a list of at least 2 increasing volume fractions in (0, 1))");
  }
  g.phis = scene.realList("surface.phis", {0.0, 1.0, true, true});
  requireIncreasing(g.phis, "surface.phis");
  g.rates = flowCurveRates(scene);
  requireIncreasing(g.rates, "shear.rates");
  g.seeds = static_cast<std::size_t>(scene.integer("flowcurve.seeds", 1, closed(1, 100)));
  return g;
}

std::size_t surfaceRunIndex(const SurfaceGrid& grid, std::size_t i, std::size_t j, std::size_t r) {
  return (i * grid.rates.size() + j) * grid.seeds + r;
}

SurfaceResult runSurface(const Scene& scene, const std::string& outDir, bool fresh) {
  const ParticleScene ps = readParticleScene(scene, true);
  const SurfaceGrid grid = readSurfaceGrid(scene);
  for (double phi : grid.phis) {  // every state point must be a valid system
    particle::SystemParams system = ps.system;
    system.phi = phi;
    particle::validate(system, ps.integrator);
  }
  std::filesystem::create_directories(outDir);
  const std::string sceneText = scene.toToml();
  const std::size_t m = grid.phis.size(), n = grid.rates.size();
  std::vector<SweepRun> runs(m * n * grid.seeds);
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      for (std::size_t r = 0; r < grid.seeds; ++r) {
        const std::size_t k = surfaceRunIndex(grid, i, j, r);
        SweepRun& run = runs[k];
        run.phi = grid.phis[i];
        run.rate = grid.rates[j];
        run.seed = ps.system.seed + k;
        const std::string name = grid.seeds == 1 ? fmt::format("phi_{:02d}_rate_{:02d}", i, j)
                                                 : fmt::format("phi_{:02d}_rate_{:02d}_seed_{}", i, j, r);
        run.dir = (std::filesystem::path(outDir) / name).string();
        run.sceneNote = fmt::format("\n# surface run {} phi {} rate {}\n", k, run.phi, run.rate);
        run.name = fmt::format("phi {} rate {}", run.phi, run.rate);
      }
    }
  }
  const std::vector<SweepPoint> swept = runSweep(ps, runs, sweepWorkers(scene), sceneText, fresh, "surface");
  if (!ensemble::isOutputRank()) return {};  // rank 0 writes the files

  SurfaceResult result;
  Surface& s = result.surface;
  s.phi = grid.phis;
  s.rate = grid.rates;
  s.scene = sceneText;
  s.stressXy.assign(m, std::vector<double>(n));
  s.stressXySem = s.pressure = s.pressureSem = s.stressXy;
  Json points = Json::array();
  double cpu = 0;
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      std::vector<particle::MeanSem> shear, normal;
      std::vector<Json> perSeed;
      for (std::size_t r = 0; r < grid.seeds; ++r) {
        const SweepPoint& p = swept[surfaceRunIndex(grid, i, j, r)];
        shear.push_back(p.window.stage.means.at("stress_xy"));
        normal.push_back(p.window.stage.means.at("stress_yy"));
        perSeed.push_back(sweepPointJson(p));
      }
      const particle::MeanSem sxy = combineSeedValues(shear);
      const particle::MeanSem syy = combineSeedValues(normal);  // tensile positive
      s.stressXy[i][j] = sxy.mean;
      s.stressXySem[i][j] = sxy.sem;
      s.pressure[i][j] = -syy.mean;
      s.pressureSem[i][j] = syy.sem;
      Json point = {{"phi", grid.phis[i]}};
      point.update(combineSeedPoints(perSeed));
      cpu += point["wall_seconds"].get<double>();
      points.push_back(point);
    }
  }
  Json& summary = result.summary;
  summary["command"] = "surface";
  summary["phis"] = grid.phis;
  summary["rates"] = grid.rates;
  summary["seeds_per_point"] = grid.seeds;
  summary["points"] = points;
  summary["cpu_seconds"] = cpu;
  if (ensemble::ranks() > 1) {
    summary["mpi_ranks"] = ensemble::ranks();
    summary["run_ranks"] = ensemble::jobRanks(runs.size());
  }
  summary["scene"] = sceneText;
  // surface.json first: a folder with summary.json holds a complete result
  writeJsonFile(outDir, surfaceJson(s), "surface.json");
  writeJsonFile(outDir, summary);
  return result;
}

}  // namespace rheoband::coupling
