// rheoband validate [--quick] --out DIR: the validation suite (coupling/validate.hpp).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "coupling/cli/common.hpp"
#include "coupling/validate.hpp"

namespace rheoband::cli {

namespace {
struct ValidateCommand {
  bool quick = false;
  bool quiet = false;
  std::string out = "validation";
  std::vector<std::string> only;
};
}  // namespace

void registerValidate(CLI::App& app) {
  auto cmd = std::make_shared<ValidateCommand>();
  auto* sub = app.add_subcommand(
      "validate", "run the validation suite against the paper; DIR/summary.json per check");
  sub->add_flag("--quick", cmd->quick, "only the quick checks (a few CPU minutes)");
  sub->add_flag("--quiet", cmd->quiet, "no progress lines on stderr");
  sub->add_option("--out", cmd->out, "output directory")->capture_default_str();
  sub->add_option("--only", cmd->only, "run only these checks (names as in summary.json)")
      ->delimiter(',');
  sub->callback([cmd]() {
    coupling::OutputFolder folder(cmd->out, {"summary.json"});
    const auto summary = runStaged(folder, false, [&](const std::string& staging) {
      return coupling::runValidation(staging, cmd->quick, !cmd->quiet, cmd->only);
    });
    std::printf("validate: %d of %d checks pass (%.0f CPU s); %s/summary.json\n",
                summary["passed"].get<int>(), summary["total"].get<int>(),
                summary["cpu_seconds"].get<double>(), cmd->out.c_str());
  });
}

}  // namespace rheoband::cli
