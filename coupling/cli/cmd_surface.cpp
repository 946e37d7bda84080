// rheoband surface SCENE: small-N steady shear on the grid surface.phis x shear.rates.
#include <cstdio>
#include <memory>

#include "coupling/cli/common.hpp"
#include "coupling/mpi_ensemble.hpp"
#include "coupling/surface_sweep.hpp"

namespace rheoband::cli {

namespace {
struct SurfaceCommand {
  CommonOptions common;
  bool fresh = false;
};
}  // namespace

void registerSurface(CLI::App& app) {
  auto cmd = std::make_shared<SurfaceCommand>();
  auto* sub = app.add_subcommand(
      "surface", "steady-shear runs on a grid of volume fractions x rates: stress and normal stress");
  addCommonOptions(*sub, cmd->common, false);
  sub->add_flag("--fresh", cmd->fresh, "ignore checkpoints in --out and start over");
  sub->callback([cmd]() {
    const coupling::Scene scene = loadScene(cmd->common);
    coupling::OutputFolder folder(cmd->common.out, {"surface.json", "summary.json"}, {cmd->common.scene});
    particle::installInterruptHandlers();  // each run checkpoints and stops
    const auto result = runStaged(folder, cmd->fresh, [&](const std::string& staging) {
      return coupling::runSurface(scene, staging, cmd->fresh);
    });
    if (!coupling::ensemble::isOutputRank()) return;  // rank 0 wrote the files
    std::printf("surface: %zu x %zu points written to %s/surface.json\n", result.surface.phi.size(),
                result.surface.rate.size(), cmd->common.out.c_str());
  });
}

}  // namespace rheoband::cli
