#pragma once
// What every subcommand shares: a scene file, --set overrides, --out.
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "coupling/scene.hpp"

namespace rheoband::cli {

struct CommonOptions {
  std::string scene;                 // empty: the command's embedded default
  std::vector<std::string> overrides;  // --set key=value
  std::string out = "out";
};

void addCommonOptions(CLI::App& command, CommonOptions& options, bool sceneRequired);

// Reads the scene (or `embeddedDefault` when no file was given), applies the overrides and
// rejects unknown keys.
coupling::Scene loadScene(const CommonOptions& options, const std::string& embeddedDefault = "");

// Each subcommand lives in its own cmd_*.cpp and registers itself here. A callback returns the
// process exit status; std::invalid_argument from anywhere becomes a one-line error and exit 2.
void registerShear(CLI::App& app);
void registerFlowCurve(CLI::App& app);
void registerSurface(CLI::App& app);
void registerBand(CLI::App& app);
void registerPipeline(CLI::App& app);
void registerCompare(CLI::App& app);
void registerFit(CLI::App& app);
void registerPredict(CLI::App& app);
void registerAnalyze(CLI::App& app);
void registerValidate(CLI::App& app);
void registerExport(CLI::App& app);
void registerImport(CLI::App& app);
void registerPlot(CLI::App& app);

// The figures of a pipeline output folder (cmd_plot.cpp): nothing when they were drawn, else the
// one-line reason there are none (no python3, no matplotlib, the script failed). Throws
// std::invalid_argument when `dir` is not a pipeline output folder.
std::optional<std::string> drawPipelineFigures(const std::string& dir);

}  // namespace rheoband::cli
