// rheoband band SCENE: large runs with velocity profiles and band analysis.
#include <cstdio>
#include <memory>

#include "coupling/band.hpp"
#include "coupling/cli/common.hpp"

namespace rheoband::cli {

namespace {
constexpr const char* kDefaultBandScene = R"(# a banding run: N = 4000 at phi = 0.70, u = 0.05, b = 0.5
[system]
n = 4000
phi = 0.70
u = 0.05
damping = 0.5
[integrator]
dt = 0.05
[shear]
rate = 1e-3
[band]
transient_strain = 2.0
measure_strain = 8.0
)";

struct BandCommand {
  CommonOptions common;
  bool fresh = false;
};
}  // namespace

void registerBand(CLI::App& app) {
  auto cmd = std::make_shared<BandCommand>();
  auto* sub = app.add_subcommand("band", "large runs with profiles and band analysis (or a ramp)");
  addCommonOptions(*sub, cmd->common, false);
  sub->add_flag("--fresh", cmd->fresh, "ignore checkpoints in --out and start over");
  sub->callback([cmd]() {
    const coupling::Scene scene = loadScene(cmd->common, kDefaultBandScene);
    coupling::OutputFolder folder(cmd->common.out, {"band.h5", "summary.json"}, {cmd->common.scene});
    particle::installInterruptHandlers();  // each run checkpoints and stops
    const auto summary = runStaged(folder, cmd->fresh, [&](const std::string& staging) {
      return coupling::runBand(scene, staging, cmd->fresh);
    });
    for (const auto& p : summary["points"]) {
      const auto& d = p["band_density"];
      std::printf("band: rate %.4g banded %s fluid fraction %s interface width %s phi_low %s%s phi_high %s%s\n",
                  p["rate"].get<double>(), p["band"]["banded"].get<bool>() ? "yes" : "no",
                  p["band"]["fraction_high"].dump().c_str(), p["band"]["interface_width"].dump().c_str(),
                  d["phi_low"].dump().c_str(), d["drifting_low"].get<bool>() ? " (drifting)" : "",
                  d["phi_high"].dump().c_str(), d["drifting_high"].get<bool>() ? " (drifting)" : "");
    }
  });
}

}  // namespace rheoband::cli
