// rheoband compare --predict DIR --band DIR: prediction against measurement, rate by rate.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "coupling/cli/common.hpp"
#include "coupling/pipeline.hpp"
#include "coupling/summary.hpp"

namespace rheoband::cli {

namespace {
struct CompareCommand {
  std::string predict, band, out = "out/compare";
};

std::string summaryPath(const std::string& dir) {
  return std::filesystem::is_directory(dir) ? (std::filesystem::path(dir) / "summary.json").string() : dir;
}
}  // namespace

void registerCompare(CLI::App& app) {
  auto cmd = std::make_shared<CompareCommand>();
  auto* sub = app.add_subcommand("compare", "prediction (pipeline's predict/) against large runs (band/)");
  sub->add_option("--predict", cmd->predict, "directory (or summary.json) of a prediction")->required();
  sub->add_option("--band", cmd->band, "directory (or summary.json) of `rheoband band`")->required();
  sub->add_option("--out", cmd->out, "output directory")->capture_default_str();
  sub->callback([cmd]() {
    const coupling::Json prediction = coupling::readJsonFile(summaryPath(cmd->predict));
    const coupling::Json band = coupling::readJsonFile(summaryPath(cmd->band));
    if (!prediction.contains("predictions") || !band.contains("points")) {
      throw std::invalid_argument(
          "compare: --predict needs a summary with `predictions` and --band one with `points`");
    }
    const coupling::Json rows = coupling::compareRuns(prediction, band);
    if (rows.empty()) throw std::invalid_argument("compare: no rate is in both summaries");
    coupling::writeJsonFile(cmd->out, coupling::Json{{"comparison", rows}});
    std::printf("%s\n", rows.dump(2).c_str());
  });
}

}  // namespace rheoband::cli
