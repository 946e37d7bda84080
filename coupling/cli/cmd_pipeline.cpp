// rheoband pipeline [SCENE]: flow curve, fit, large runs, prediction, comparison.
#include <cmath>
#include <cstdio>
#include <memory>

#include <fmt/format.h>

#include "coupling/cli/common.hpp"
#include "coupling/pipeline.hpp"

namespace rheoband::cli {

namespace {
struct PipelineCommand {
  CommonOptions common;
  bool fresh = false;
};

std::string cell(const coupling::Json& j) {
  if (!j.is_object() || !j["mean"].is_number()) return "      -       ";
  return j["sem"].is_number() ? fmt::format("{:.4g} ± {:.2g}", j["mean"].get<double>(), j["sem"].get<double>())
                              : fmt::format("{:.4g}", j["mean"].get<double>());
}
}  // namespace

void registerPipeline(CLI::App& app) {
  auto cmd = std::make_shared<PipelineCommand>();
  auto* sub = app.add_subcommand("pipeline", "everything: flow curve, fit, large runs, prediction, comparison");
  addCommonOptions(*sub, cmd->common, false);
  sub->add_flag("--fresh", cmd->fresh, "ignore checkpoints in --out and start over");
  sub->callback([cmd]() {
    const coupling::Scene scene = loadScene(cmd->common, coupling::defaultPipelineScene());
    const auto summary = coupling::runPipeline(scene, cmd->common.out, cmd->fresh);
    std::printf("kappa = %.4g (%s)\n", summary["kappa"].get<double>(),
                summary["kappa_source"].get<std::string>().c_str());
    std::printf("%-10s %-20s %-20s %-22s %-22s %-20s %-20s\n", "rate", "predicted fraction",
                "measured fraction", "predicted stress", "measured stress", "predicted width",
                "measured width");
    for (const auto& r : summary["comparison"]) {
      std::printf("%-10.4g %-20s %-20s %-22s %-22s %-20s %-20s\n", r["rate"].get<double>(),
                  cell(r["predicted_fraction"]).c_str(), cell(r["measured_fraction"]).c_str(),
                  cell(r["predicted_stress"]).c_str(), cell(r["measured_stress"]).c_str(),
                  cell(r["predicted_width"]).c_str(), cell(r["measured_width"]).c_str());
    }
    const auto& cpu = summary["cpu_seconds"];
    std::printf("CPU seconds: flow curve %.0f, large runs %.0f (ratio %.2f); wall %.0f s\n",
                cpu["flow_curve"].get<double>(), cpu["large_runs"].get<double>(),
                cpu["ratio"].get<double>(), summary["wall_seconds"].get<double>());
  });
}

}  // namespace rheoband::cli
