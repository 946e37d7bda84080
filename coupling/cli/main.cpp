// rheoband: the command-line program. Subcommands are registered from cmd_*.cpp.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "coupling/cli/common.hpp"
#include "coupling/mpi_ensemble.hpp"
#include "particle/interrupt.hpp"
#include "particle/simd_path.hpp"
#include "particle/text_excerpt.hpp"

namespace rheoband::cli {

void addCommonOptions(CLI::App& command, CommonOptions& options, bool sceneRequired) {
  auto* scene = command.add_option("scene", options.scene, "scene file (TOML)");
  if (sceneRequired) scene->required();
  command.add_option("--set", options.overrides, "override a scene key: --set system.phi=0.7")
      ->take_all();
  command.add_option("--out", options.out, "output directory")->capture_default_str();
}

coupling::Scene loadScene(const CommonOptions& options, const std::string& embeddedDefault) {
  coupling::Scene scene = options.scene.empty()
                              ? coupling::Scene::fromString(embeddedDefault, "embedded default")
                              : coupling::Scene::fromFile(options.scene);
  for (const auto& assignment : options.overrides) scene.set(assignment);
  scene.rejectUnknownKeys();
  return scene;
}

}  // namespace rheoband::cli

namespace {
// Every message printed is one printable line, whatever input it quotes (the parsers quote
// excerpts already; this covers any other path).
std::string shown(const char* message) { return rheoband::particle::excerpt(message, 4000); }
}  // namespace

int main(int argc, char** argv) {
  // MPI when launched by mpirun or srun (coupling/mpi_ensemble.hpp); finalized when main returns
  const rheoband::coupling::ensemble::MpiRuntime mpi(argc, argv);
  if (rheoband::coupling::ensemble::ranks() > 1) {
    const std::string command = argc > 1 ? argv[1] : "";
    if (command != "flowcurve" && command != "surface") {
      if (rheoband::coupling::ensemble::isOutputRank()) {
        std::fprintf(stderr, "rheoband: error: '%s' runs in one process; mpirun -n K spreads the runs of flowcurve and surface\n",
                     command.c_str());
      }
      return 2;
    }
  }
  CLI::App app{"rheoband: shear banding of soft attractive particles, from MD to continuum"};
  app.require_subcommand(1);
  rheoband::cli::registerShear(app);
  rheoband::cli::registerFlowCurve(app);
  rheoband::cli::registerSurface(app);
  rheoband::cli::registerFit(app);
  rheoband::cli::registerPredict(app);
  rheoband::cli::registerValidate(app);
#ifdef RHEOBAND_HAVE_ANALYZE  // built with the observables (RHEOBAND_OBSERVABLES)
  rheoband::cli::registerAnalyze(app);
  rheoband::cli::registerBand(app);
  rheoband::cli::registerPipeline(app);
  rheoband::cli::registerCompare(app);
  rheoband::cli::registerExport(app);
  rheoband::cli::registerImport(app);
  rheoband::cli::registerPlot(app);
#endif
  try {  // RHEOBAND_SIMD is checked before any work: a path this CPU lacks is an input error
    rheoband::particle::engineSimdPath();
  } catch (const rheoband::particle::SimdPathError& e) {
    std::fprintf(stderr, "rheoband: error: %s\n", e.what());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "rheoband: error: %s\n", shown(e.what()).c_str());
    return 2;
  } catch (const rheoband::particle::Interrupted& e) {  // checkpoint written: exit 128 + signal
    std::fprintf(stderr, "rheoband: %s\n", e.what());
    return 128 + e.signal;
  } catch (const std::exception& e) {
    if (const int signal = rheoband::particle::interruptSignal(); signal != 0) {  // runs in threads
      std::fprintf(stderr, "rheoband: interrupted; rerun the same command to resume\n");
      return 128 + signal;
    }
    std::fprintf(stderr, "rheoband: failed: %s\n", shown(e.what()).c_str());
    return 3;
  }
  return 0;
}
