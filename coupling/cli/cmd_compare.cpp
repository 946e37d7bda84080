// rheoband compare --predict DIR --band DIR [--band DIR ...]: prediction against measurement,
// rate by rate. Several --band directories (independent seeds of the same large runs) are
// averaged rate by rate, like the seeds of one run with band.seeds.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "coupling/cli/common.hpp"
#include "coupling/output_folder.hpp"
#include "coupling/pipeline.hpp"
#include "coupling/summary.hpp"

namespace rheoband::cli {

namespace {
struct CompareCommand {
  std::string predict, out = "out/compare";
  std::vector<std::string> bands;
};

std::string summaryPath(const std::string& dir) {
  return std::filesystem::is_directory(dir) ? (std::filesystem::path(dir) / "summary.json").string() : dir;
}
}  // namespace

void registerCompare(CLI::App& app) {
  auto cmd = std::make_shared<CompareCommand>();
  auto* sub = app.add_subcommand("compare", "prediction (pipeline's predict/) against large runs (band/)");
  sub->add_option("--predict", cmd->predict, "directory (or summary.json) of a prediction")->required();
  sub->add_option("--band", cmd->bands,
                  "directory (or summary.json) of `rheoband band`; repeat for more seeds")
      ->required();
  sub->add_option("--out", cmd->out, "output directory")->capture_default_str();
  sub->callback([cmd]() {
    std::vector<std::string> inputs = {summaryPath(cmd->predict)};
    for (const std::string& dir : cmd->bands) inputs.push_back(summaryPath(dir));
    coupling::OutputFolder folder(cmd->out, {"summary.json"}, inputs);
    const coupling::Json prediction = coupling::readJsonFile(summaryPath(cmd->predict));
    if (!prediction.contains("predictions")) {
      throw std::invalid_argument("compare: --predict needs a summary with `predictions`");
    }
    coupling::Json band = {{"points", coupling::Json::array()}};
    for (const std::string& dir : cmd->bands) {
      const coupling::Json one = coupling::readJsonFile(summaryPath(dir));
      if (!one.contains("points") || !one["points"].is_array()) {
        throw std::invalid_argument(
            fmt::format("compare: --band {} needs a summary with a list `points`", dir));
      }
      for (const auto& point : one["points"]) band["points"].push_back(point);
    }
    const coupling::Json rows = coupling::compareRuns(prediction, band);
    if (rows.empty()) throw std::invalid_argument("compare: no rate is in both summaries");
    try {
      folder.writeJson("summary.json", coupling::Json{{"comparison", rows}});
      folder.commit();
    } catch (const std::runtime_error& e) {  // a failed write
      throw std::runtime_error(fmt::format("{}; {}", e.what(), folder.partialNote()));
    }
    std::printf("%s\n", rows.dump(2).c_str());
  });
}

}  // namespace rheoband::cli
