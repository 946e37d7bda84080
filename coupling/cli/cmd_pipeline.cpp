// rheoband pipeline [SCENE]: flow curve, fit, large runs, prediction, comparison, then the
// figures (`rheoband plot`).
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

using coupling::meanSemCell;
using coupling::measuredCell;

std::string yesNo(const coupling::Json& j) {
  if (!j.is_boolean()) return "-";
  return j.get<bool>() ? "yes" : "no";
}

std::string number(const coupling::Json& j) { return j.is_number() ? fmt::format("{}", j.dump()) : "-"; }

void printTable(const coupling::Json& summary) {
  std::printf("kappa = %.4g (%s)\n", summary["kappa"].get<double>(),
              summary["kappa_source"].get<std::string>().c_str());
  std::printf("%-9s %-18s %-30s %-30s %-9s %-10s %-22s %-22s\n", "rate", "predicted fraction",
              "measured fraction (tanh pair)", "measured fraction (threshold)", "within 2se*",
              "seeds 0.05*", "predicted stress", "measured stress");
  for (const auto& r : summary["comparison"]) {
    const bool threshold = r.contains("measured_fraction_threshold_banded");
    std::printf("%-9.4g %-18s %-30s %-30s %-9s %-10s %-22s %-22s\n", r["rate"].get<double>(),
                meanSemCell(r["predicted_fraction"]).c_str(),
                measuredCell(r, "measured_fraction_banded", "measured_banded_seeds").c_str(),
                threshold ? measuredCell(r, "measured_fraction_threshold_banded", "measured_banded_threshold_seeds").c_str()
                          : "-",
                yesNo(r["within_2se"].value(threshold ? "fraction_threshold" : "fraction", coupling::Json())).c_str(),
                number(r["seeds_to_resolve_0.05"].value(threshold ? "fraction_threshold" : "fraction", coupling::Json())).c_str(),
                meanSemCell(r["predicted_stress"]).c_str(), meanSemCell(r["measured_stress"]).c_str());
  }
  std::printf("* of the threshold fraction over its banded seeds: prediction and measurement within two\n"
              "  combined standard errors; seeds that would resolve 0.05 at two standard errors\n");
  std::printf("%-9s %-22s %-30s %-22s %-30s %-14s\n", "rate", "predicted phi_low", "measured phi_low",
              "predicted phi_high", "measured phi_high", "density drift");
  for (const auto& r : summary["comparison"]) {
    const int seeds = r["seeds"].get<int>();
    std::printf("%-9.4g %-22s %-30s %-22s %-30s %-14s\n", r["rate"].get<double>(),
                meanSemCell(r["predicted_phi_low"]).c_str(),
                measuredCell(r, "measured_phi_low", "measured_banded_threshold_seeds").c_str(),
                meanSemCell(r["predicted_phi_high"]).c_str(),
                measuredCell(r, "measured_phi_high", "measured_banded_threshold_seeds").c_str(),
                fmt::format("{}/{} seeds", r.value("measured_density_drifting_seeds", 0), seeds).c_str());
  }
  // what the band densities are made of: normal stress, voids, the particle phase's density
  const auto& rows = summary["comparison"];
  if (!rows.empty() && rows.front().contains("measured_phi_material_low")) {
    std::printf("%-9s %-24s %-24s %-22s %-22s %-22s %-22s\n", "rate", "-sigma_yy slow band",
                "-sigma_yy fast band", "cavity slow band", "cavity fast band", "particle phase slow",
                "particle phase fast");
    for (const auto& r : rows) {
      std::printf("%-9.4g %-24s %-24s %-22s %-22s %-22s %-22s\n", r["rate"].get<double>(),
                  meanSemCell(r.value("measured_normal_stress_low", coupling::Json())).c_str(),
                  meanSemCell(r.value("measured_normal_stress_high", coupling::Json())).c_str(),
                  meanSemCell(r.value("measured_cavity_low", coupling::Json())).c_str(),
                  meanSemCell(r.value("measured_cavity_high", coupling::Json())).c_str(),
                  meanSemCell(r.value("measured_phi_material_low", coupling::Json())).c_str(),
                  meanSemCell(r.value("measured_phi_material_high", coupling::Json())).c_str());
    }
  }
  const auto& cpu = summary["cpu_seconds"];
  std::printf("CPU seconds: flow curve %.0f, surface %.0f, large runs %.0f (ratio %.2f); wall %.0f s\n",
              cpu["flow_curve"].get<double>(), cpu.value("surface", 0.0), cpu["large_runs"].get<double>(),
              cpu["ratio"].get<double>(), summary["wall_seconds"].get<double>());
}
}  // namespace

void registerPipeline(CLI::App& app) {
  auto cmd = std::make_shared<PipelineCommand>();
  auto* sub = app.add_subcommand("pipeline", "everything: flow curve, fit, large runs, prediction, comparison");
  addCommonOptions(*sub, cmd->common, false);
  sub->add_flag("--fresh", cmd->fresh, "ignore checkpoints in --out and start over");
  sub->callback([cmd]() {
    const coupling::Scene scene = loadScene(cmd->common, coupling::defaultPipelineScene());
    coupling::OutputFolder folder(cmd->common.out, {"summary.json"}, {cmd->common.scene});
    particle::installInterruptHandlers();  // each run checkpoints and stops
    const auto summary = runStaged(folder, cmd->fresh, [&](const std::string& staging) {
      return coupling::runPipeline(scene, staging, cmd->fresh);
    });
    printTable(summary);
    // The results are complete; the figures are an extra step that may be missing.
    if (const auto failure = drawPipelineFigures(cmd->common.out))
      std::fprintf(stderr, "pipeline: %s; the results in '%s' are complete\n", failure->c_str(),
                   cmd->common.out.c_str());
  });
}

}  // namespace rheoband::cli
