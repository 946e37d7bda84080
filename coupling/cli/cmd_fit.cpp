// rheoband fit FLOWCURVE_DIR --out DIR: constitutive fits of a measured flow curve.
#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "coupling/cli/common.hpp"
#include "coupling/fit.hpp"

namespace rheoband::cli {

namespace {
struct FitCommandOptions {
  std::string flowCurve;
  std::string scene;  // optional: only its fit.* keys matter
  std::vector<std::string> overrides;
  std::string out = "out";
};
}  // namespace

void registerFit(CLI::App& app) {
  auto options = std::make_shared<FitCommandOptions>();
  auto* cmd = app.add_subcommand(
      "fit", "weighted least-squares fits of constitutive forms to a flow curve (docs/fitting.md)");
  cmd->add_option("flowcurve", options->flowCurve,
                  "directory written by `rheoband flowcurve` (or its summary.json)")
      ->required();
  cmd->add_option("--scene", options->scene, "scene file whose fit.* keys set the options");
  cmd->add_option("--set", options->overrides,
                  "override a fit key: --set fit.models=herschel_bulkley,attractive_bagnold")
      ->take_all();
  cmd->add_option("--out", options->out, "output directory")->capture_default_str();
  cmd->callback([options] {
    coupling::Scene scene = options->scene.empty() ? coupling::Scene::fromString("", "fit options")
                                                   : coupling::Scene::fromFile(options->scene);
    for (const auto& assignment : options->overrides) scene.set(assignment);
    scene.rejectUnknownKeys();
    const auto fitOptions = coupling::fitOptionsFromScene(scene);
    coupling::OutputFolder folder(options->out, {"flow_curve.json", "summary.json"},
                                  {options->flowCurve, options->scene});
    const auto report = runStaged(folder, true, [&](const std::string& staging) {
      return coupling::runFit(options->flowCurve, staging, fitOptions);
    });
    for (const auto& f : report.fits) {
      std::string window = "none";
      if (f.window)
        window = fmt::format("[{:.4g} +- {:.2g}, {:.4g} +- {:.2g}]", f.window->best.low,
                             f.window->lowSem, f.window->best.high, f.window->highSem);
      std::printf("%-20s chi2/dof = %-10.4g aicc = %-12.6g unstable window %s\n", f.model.c_str(),
                  f.reducedChi2, f.aicc, window.c_str());
    }
    std::printf("best: %s; flow curve for the continuum: %s/flow_curve.json (%s)\n",
                report.best.c_str(), options->out.c_str(),
                (report.bestNonMonotonic.empty() ? report.best : report.bestNonMonotonic).c_str());
  });
}

}  // namespace rheoband::cli
