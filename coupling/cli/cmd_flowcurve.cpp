// rheoband flowcurve SCENE: steady-shear runs at many rates.
#include <cstdio>
#include <memory>

#include "coupling/cli/common.hpp"
#include "coupling/output_folder.hpp"
#include "particle/interrupt.hpp"
#include "coupling/flowcurve.hpp"
#include "coupling/mpi_ensemble.hpp"

namespace rheoband::cli {

namespace {
constexpr const char* kDefaultFlowCurveScene = R"(# a quick flow curve (about a minute on two cores)
[system]
n = 500
phi = 0.75
u = 0.05
damping = 0.5
[integrator]
dt = 0.05
[shear]
rates = [3e-3, 1e-2, 3e-2]
transient_strain = 1.0
measure_strain = 2.0
)";

struct FlowCurveCommand {
  CommonOptions common;
  bool fresh = false;
};
}  // namespace

void registerFlowCurve(CLI::App& app) {
  auto cmd = std::make_shared<FlowCurveCommand>();
  auto* sub = app.add_subcommand("flowcurve", "steady-shear runs at a list of rates");
  addCommonOptions(*sub, cmd->common, false);
  sub->add_flag("--fresh", cmd->fresh, "ignore checkpoints in --out and start over");
  sub->callback([cmd]() {
    const coupling::Scene scene = loadScene(cmd->common, kDefaultFlowCurveScene);
    coupling::OutputFolder folder(cmd->common.out, {"summary.json"}, {cmd->common.scene});
    particle::installInterruptHandlers();  // each rate's run checkpoints and stops
    const auto summary = runStaged(folder, cmd->fresh, [&](const std::string& staging) {
      return coupling::runFlowCurve(scene, staging, cmd->fresh);
    });
    if (!coupling::ensemble::isOutputRank()) return;  // rank 0 wrote the files
    std::printf("flowcurve: %zu points written to %s/summary.json\n", summary["points"].size(),
                cmd->common.out.c_str());
  });
}

}  // namespace rheoband::cli
