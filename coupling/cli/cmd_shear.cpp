// rheoband shear SCENE: one steady-shear run.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include <omp.h>

#include "coupling/cli/common.hpp"
#include "coupling/default_scenes.hpp"
#include "coupling/output_folder.hpp"
#include "coupling/particle_scene.hpp"
#include "coupling/shear_summary.hpp"
#include "coupling/summary.hpp"
#include "particle/interrupt.hpp"
#include "particle/simd_path.hpp"
#ifdef RHEOBAND_HAVE_ANALYZE
#include "particle/observables/non_affine_dynamics.hpp"
#include "particle/observables/structure_factor.hpp"
#endif

namespace rheoband::cli {

namespace {

struct ShearCommand {
  CommonOptions common;
  bool fresh = false;
};

void runShearCommand(const ShearCommand& cmd) {
  const coupling::Scene scene = loadScene(cmd.common, coupling::kShearDefaultScene);
  const coupling::ParticleScene ps = coupling::readParticleScene(scene, false);
  if (ps.integrator.threads > 0) omp_set_num_threads(ps.integrator.threads);
  // handlers first: once the lock file exists, a signal is a clean stop
  particle::installInterruptHandlers();
  // summary.json last: it marks a complete result
  coupling::OutputFolder folder(cmd.common.out, {"shear.h5", "checkpoint.bin", "summary.json"},
                                {cmd.common.scene});
  particle::ShearRunOptions options = coupling::shearOptions(ps, ps.rates.front());
  options.scene = scene.toToml();
  options.h5mdPath = folder.partial("shear.h5");  // renamed to shear.h5 when the run is complete
  options.checkpointPath = folder.path("checkpoint.bin");
  if (cmd.fresh) std::filesystem::remove(options.checkpointPath);
  coupling::Json summary;
  summary["command"] = "shear";
  // Observables beyond the thermo ones run only when the scene asks for them.
  const bool wantSq = scene.boolean("observables.structure_factor", false);
  const bool wantMsd = scene.boolean("observables.non_affine", false);
  const auto every = scene.integer("observables.every", 10, coupling::closed(1, 1e9));
#ifdef RHEOBAND_HAVE_ANALYZE
  particle::StructureFactorOptions sqOptions;
  sqOptions.qMax = scene.real("observables.q_max", 10.0, coupling::above(0.0));
  particle::StructureFactor structure(sqOptions);
  particle::NonAffineOptions naOptions;
  naOptions.rate = ps.rates.front();
  particle::NonAffineDynamics nonAffine(naOptions);
  long long samples = 0;
  if (wantSq || wantMsd) {
    options.hook = [&](const particle::Simulation& sim, std::size_t) {
      if (samples++ % every != 0) return;
      if (wantSq) structure.sample(sim.state(), sim.box(), sim.time());
      if (wantMsd) nonAffine.sample(sim.state(), sim.box(), sim.time());
    };
  }
#else
  if (wantSq || wantMsd) {
    throw std::invalid_argument("observables.* need the build with RHEOBAND_OBSERVABLES=ON");
  }
#endif
  try {
    const particle::ShearRunResult result = particle::runShear(ps.system, ps.integrator, options);
    const auto& stage = result.stages.front();
    summary.update(coupling::stageJson(stage));
    // the stationary part judged from the data, as flowcurve and surface judge their runs
    summary["steady"] = coupling::steadyJson(
        coupling::steadyWindow(result, ps.blocks, ps.rates.front(), ps.system));
    summary["steps"] = result.steps;
    summary["wall_seconds"] = result.wallSeconds;
    summary["ns_per_particle_step"] = result.nsPerParticleStep;
    summary["resumed"] = result.resumed;
    summary["threads"] = omp_get_max_threads();
    summary["simd_path"] = particle::simdPathName(particle::engineSimdPath());
#ifdef RHEOBAND_HAVE_ANALYZE
    if (wantSq) {
      const auto sq = structure.result();
      summary["structure_factor"] = {{"q", sq.q},           {"S", sq.S},          {"S_sem", sq.SSem},
                                     {"S00", sq.S00},       {"S11", sq.S11},      {"S01", sq.S01},
                                     {"peak_q", sq.peakQ},  {"peak_S", sq.peakS}, {"peak_S_sem", sq.peakSSem},
                                     {"samples", sq.samples}};
    }
    if (wantMsd) {
      const auto na = nonAffine.result();
      summary["non_affine"] = {
          {"lag", na.lag}, {"msd_x", na.msdX}, {"msd_y", na.msdY},
          {"mean_square_vx", coupling::meanSem(na.meanSquareVx.mean, na.meanSquareVx.sem)},
          {"mean_square_vy", coupling::meanSem(na.meanSquareVy.mean, na.meanSquareVy.sem)},
          {"diffusion_x", coupling::meanSem(na.diffusionX.mean, na.diffusionX.sem)},
          {"diffusion_y", coupling::meanSem(na.diffusionY.mean, na.diffusionY.sem)}};
    }
#endif
  } catch (const particle::BlowUp& e) {
    summary["error"] = e.what();
    summary["blowup_step"] = e.step;
    summary["blowup_particle"] = e.particleId;
    summary["scene"] = scene.toToml();
    try {
      folder.writeJson("summary.json", summary);
    } catch (const std::exception& w) {
      throw std::runtime_error(fmt::format("{}; {}; {}", e.what(), w.what(), folder.partialNote()));
    }
    throw std::runtime_error(fmt::format("{}; {}", e.what(), folder.partialNote()));
  } catch (const particle::Interrupted&) {
    throw;  // the checkpoint is written: the rerun resumes
  } catch (const std::runtime_error& e) {  // a failed write (disk full, permissions)
    throw std::runtime_error(fmt::format("{}; {}", e.what(), folder.partialNote()));
  }
  summary["scene"] = scene.toToml();
  folder.writeJson("summary.json", summary);
  folder.commit();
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
