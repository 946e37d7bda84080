// rheoband shear SCENE: one steady-shear run.
#include <cstdio>
#include <filesystem>
#include <memory>

#include <omp.h>

#include "coupling/cli/common.hpp"
#include "coupling/particle_scene.hpp"
#include "coupling/shear_summary.hpp"
#include "coupling/summary.hpp"

namespace rheoband::cli {

namespace {

// Finishes in seconds on one core: a small attractive system at phi = 0.75.
constexpr const char* kDefaultShearScene = R"(# rheoband default steady-shear scene
[system]
n = 1000
phi = 0.75
u = 0.02
damping = 2.0
seed = 1

[integrator]
dt = 0.02

[shear]
rate = 1e-3
transient_strain = 1.0
measure_strain = 2.0
)";

struct ShearCommand {
  CommonOptions common;
  bool fresh = false;
};

void runShearCommand(const ShearCommand& cmd) {
  const coupling::Scene scene = loadScene(cmd.common, kDefaultShearScene);
  const coupling::ParticleScene ps = coupling::readParticleScene(scene, false);
  if (ps.integrator.threads > 0) omp_set_num_threads(ps.integrator.threads);
  const std::filesystem::path out(cmd.common.out);
  std::filesystem::create_directories(out);
  particle::ShearRunOptions options = coupling::shearOptions(ps, ps.rates.front());
  options.scene = scene.toToml();
  options.h5mdPath = (out / "shear.h5").string();
  options.checkpointPath = (out / "checkpoint.bin").string();
  if (cmd.fresh) std::filesystem::remove(options.checkpointPath);
  coupling::Json summary;
  summary["command"] = "shear";
  try {
    const particle::ShearRunResult result = particle::runShear(ps.system, ps.integrator, options);
    const auto& stage = result.stages.front();
    summary.update(coupling::stageJson(stage));
    summary["steps"] = result.steps;
    summary["wall_seconds"] = result.wallSeconds;
    summary["ns_per_particle_step"] = result.nsPerParticleStep;
    summary["resumed"] = result.resumed;
    summary["threads"] = omp_get_max_threads();
  } catch (const particle::BlowUp& e) {
    summary["error"] = e.what();
    summary["blowup_step"] = e.step;
    summary["blowup_particle"] = e.particleId;
    summary["scene"] = scene.toToml();
    coupling::writeJsonFile(out.string(), summary);
    throw;
  }
  summary["scene"] = scene.toToml();
  coupling::writeJsonFile(out.string(), summary);
  std::printf("%s\n", summary.dump(2).c_str());
}

}  // namespace

void registerShear(CLI::App& app) {
  auto cmd = std::make_shared<ShearCommand>();
  auto* sub = app.add_subcommand("shear", "one steady-shear run: stress, pressure, energy, contacts");
  addCommonOptions(*sub, cmd->common, false);
  sub->add_flag("--fresh", cmd->fresh, "ignore a checkpoint in --out and start over");
  sub->callback([cmd]() { runShearCommand(*cmd); });
}

}  // namespace rheoband::cli
