// rheoband predict SCENE: the continuum prediction (selected stress, band rates and fractions,
// interface width, profile) at each rate of continuum.rate / continuum.rates.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "continuum/equal_area.hpp"
#include "coupling/cli/common.hpp"
#include "coupling/output_folder.hpp"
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

// An interface wider than the domain is no band: the gradient term would flatten any profile.
// The width is the one the solver starts from (docs/continuum.md): w = 2 min(xi_low, xi_high),
// xi = sqrt(kappa(g) / sigma'(g)) on the two band rates of the equal-area construction; it scales
// as sqrt(kappa), which gives the largest kappa allowed.
void refuseWiderThanDomain(const coupling::Scene& scene, const coupling::ContinuumScene& cs) {
  const continuum::FlowCurve& curve = *cs.problem.curve;
  const continuum::Gradient& gradient = cs.problem.gradient;
  const double height = cs.problem.height;
  for (const double rate : cs.rates) {
    const auto pair = continuum::equalAreaPair(curve, gradient, rate);
    if (!pair || !(rate > pair->rateLow && rate < pair->rateHigh)) continue;  // no interface
    const auto xi = [&](double g) { return std::sqrt(gradient.kappa(g) / std::max(curve.slope(g), 1e-300)); };
    const double width = 2.0 * std::min(xi(pair->rateLow), xi(pair->rateHigh));
    if (width < height) continue;
    const double kappaMax = gradient.kappa0 * (height / width) * (height / width);
    throw std::invalid_argument(fmt::format(
        "continuum.kappa = {:.6g} gives an interface width of {:.4g} at rate {:.6g} (2 min "
        "sqrt(kappa / sigma') at the band rates {:.4g} and {:.4g}), wider than the domain "
        "continuum.height = {:.6g}: allowed continuum.kappa < {:.4g}{}",
        gradient.kappa0, width, rate, pair->rateLow, pair->rateHigh, height, kappaMax,
        scene.has("continuum.kappa") ? "" : " (the default kappa)"));
  }
}

void runPredict(const PredictCommand& cmd) {
  const coupling::Scene scene = loadScene(cmd.common, kDefaultPredictScene);
  const coupling::ContinuumScene cs = coupling::readContinuumScene(scene);
  refuseWiderThanDomain(scene, cs);
  coupling::OutputFolder folder(cmd.common.out, {"profile.h5", "summary.json"}, {cmd.common.scene});
  coupling::ContinuumPrediction prediction = coupling::predictContinuum(cs);
  prediction.summary["profile_file"] = folder.path("profile.h5");
  prediction.summary["scene"] = scene.toToml();
  try {  // a failed write says where the partial output is
    coupling::writePredictionProfiles(folder.partial("profile.h5"), prediction.profiles);
    folder.writeJson("summary.json", prediction.summary);
    folder.commit();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("{}; {}", e.what(), folder.partialNote()));
  }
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
