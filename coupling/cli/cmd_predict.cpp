// rheoband predict SCENE: the continuum prediction (selected stress, band rates and fractions,
// interface width, profile) at each rate of continuum.rate / continuum.rates.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "coupling/cli/common.hpp"
#include "coupling/continuum_prediction.hpp"
#include "coupling/continuum_scene.hpp"
#include "coupling/summary.hpp"

namespace rheoband::cli {

namespace {

// The cubic of docs/continuum.md ("Analytic cases") at three fluid fractions; runs in milliseconds.
constexpr const char* kDefaultPredictScene = R"(# rheoband default continuum prediction
[continuum]
height = 10.0
rates = [1.6, 2.0, 2.4]
kappa = 1e-2

[continuum.flow_curve]
model = "cubic"
sigma_star = 1.0
a = 1.0
delta = 1.0
g_m = 2.0
)";

struct PredictCommand {
  CommonOptions common;
};

void runPredict(const PredictCommand& cmd) {
  const coupling::Scene scene = loadScene(cmd.common, kDefaultPredictScene);
  const coupling::ContinuumScene cs = coupling::readContinuumScene(scene);
  const std::filesystem::path out(cmd.common.out);
  std::filesystem::create_directories(out);
  coupling::ContinuumPrediction prediction = coupling::predictContinuum(cs);
  coupling::writePredictionProfiles((out / "profile.h5").string(), prediction.profiles);
  prediction.summary["profile_file"] = (out / "profile.h5").string();
  prediction.summary["scene"] = scene.toToml();
  coupling::writeJsonFile(out.string(), prediction.summary);
  for (const auto& l : prediction.lines) std::printf("%s\n", l.c_str());
}

}  // namespace

void registerPredict(CLI::App& app) {
  auto cmd = std::make_shared<PredictCommand>();
  auto* sub = app.add_subcommand(
      "predict", "continuum prediction: selected stress, band rates, fractions, interface width, profile");
  addCommonOptions(*sub, cmd->common, false);
  sub->callback([cmd] { runPredict(*cmd); });
}

}  // namespace rheoband::cli
