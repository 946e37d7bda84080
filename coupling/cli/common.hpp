#pragma once
// What every subcommand shares: a scene file, --set overrides, --out.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "coupling/output_folder.hpp"
#include "coupling/scene.hpp"
#include "particle/interrupt.hpp"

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

// Runs `body(folder.stage(fresh))` and commits the staging folder over the result. A failure's
// message (an interrupt aside: the rerun resumes from the staging folder) ends with where the
// partial output is and that the previous result is unchanged.
template <class Body>
auto runStaged(coupling::OutputFolder& folder, bool fresh, Body&& body) {
  const std::string staging = folder.stage(fresh);
  auto note = [&](const std::exception& e) { return std::string(e.what()) + "; " + folder.partialNote(); };
  try {
    auto result = body(staging);
    folder.commitStage();
    return result;
  } catch (const particle::Interrupted&) {
    throw;
  } catch (const std::invalid_argument& e) {
    if (particle::interruptSignal() != 0) throw;
    throw std::invalid_argument(note(e));
  } catch (const std::runtime_error& e) {
    if (particle::interruptSignal() != 0) throw;
    throw std::runtime_error(note(e));
  }
}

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
