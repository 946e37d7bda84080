// rheoband plot DIR: the figures of a pipeline output folder (flow_curve.png, band_profiles.png,
// fraction_vs_rate.png), drawn by plot_pipeline.py with Debian's python3, matplotlib and h5py.
// The figures are a step of their own: without python3 or matplotlib the results in DIR are
// complete all the same, and the step says so in one line.
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "coupling/cli/common.hpp"

namespace rheoband::cli {

namespace {

namespace fs = std::filesystem;

// The interpreter that sees python3-matplotlib and python3-h5py; RHEOBAND_PYTHON names another.
std::string pythonInterpreter() {
  const char* chosen = std::getenv("RHEOBAND_PYTHON");
  return chosen != nullptr && *chosen != '\0' ? chosen : "/usr/bin/python3";
}

// Installed: PREFIX/share/rheoband beside PREFIX/bin/rheoband. In a build tree: the source
// tree's examples/.
std::optional<fs::path> plotScript() {
  std::error_code error;
  const fs::path program = fs::read_symlink("/proc/self/exe", error);
  if (!error) {
    const fs::path installed =
        program.parent_path().parent_path() / "share" / "rheoband" / "plot_pipeline.py";
    if (fs::is_regular_file(installed)) return installed;
  }
  const fs::path source = fs::path(RHEOBAND_SOURCE_DIR) / "examples" / "plot_pipeline.py";
  if (fs::is_regular_file(source)) return source;
  return std::nullopt;
}

// Runs argv[0] with its output discarded; the exit status, or -1 when it could not run.
int runQuietly(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  std::fflush(nullptr);
  const pid_t child = fork();
  if (child < 0) return -1;
  if (child == 0) {
    if (std::FILE* null = std::freopen("/dev/null", "w", stdout)) dup2(fileno(null), STDERR_FILENO);
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::optional<std::string> drawPipelineFigures(const std::string& dir) {
  if (!fs::is_regular_file(fs::path(dir) / "summary.json") ||
      !fs::is_regular_file(fs::path(dir) / "predict" / "summary.json"))
    throw std::invalid_argument(fmt::format(
        "plot: '{}' is not the output folder of `rheoband pipeline` (it needs summary.json and "
        "predict/summary.json)",
        dir));
  const std::string python = pythonInterpreter();
  if (access(python.c_str(), X_OK) != 0)
    return fmt::format("no figures: {} is missing (install python3-matplotlib and python3-h5py)",
                       python);
  if (runQuietly({python, "-c", "import matplotlib, h5py"}) != 0)
    return fmt::format("no figures: {} has no matplotlib or h5py (install python3-matplotlib and "
                       "python3-h5py)",
                       python);
  const auto script = plotScript();
  if (!script)
    return "no figures: plot_pipeline.py is not in share/rheoband beside the program";
  const int status = runQuietly({python, script->string(), dir});
  if (status != 0)
    return fmt::format("no figures: '{} {} {}' exited with status {}", python, script->string(),
                       dir, status);
  return std::nullopt;
}

void registerPlot(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  auto* sub = app.add_subcommand("plot", "figures of a pipeline output folder (python3, matplotlib)");
  sub->add_option("dir", *dir, "output folder of `rheoband pipeline`")->required();
  sub->callback([dir]() {
    if (const auto failure = drawPipelineFigures(*dir))
      throw std::runtime_error(fmt::format("plot: {}; the results in '{}' are unchanged", *failure, *dir));
    std::printf("figures in %s: flow_curve.png, band_profiles.png, fraction_vs_rate.png\n",
                dir->c_str());
  });
}

}  // namespace rheoband::cli
