// rheoband validate [--quick] --out DIR: the validation suite (coupling/validate.hpp);
// rheoband validate --paper [--dry-run] --out DIR: the paper-parameter campaign
// (coupling/paper_campaign.hpp).
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "coupling/cli/common.hpp"
#include "coupling/paper_campaign.hpp"
#include "coupling/validate.hpp"
#include "particle/interrupt.hpp"

namespace rheoband::cli {

namespace {
struct ValidateCommand {
  bool quick = false;
  bool quiet = false;
  bool paper = false;
  bool dryRun = false;
  int workers = 2;
  double nsPerParticleStep = 20.0;
  std::string out = "validation";
  std::vector<std::string> only;
};

void dryRun(const ValidateCommand& cmd) {
  const auto plan = coupling::paperCampaign();
  const auto e = coupling::estimateCampaign(plan, cmd.nsPerParticleStep);
  std::printf("validate --paper: %zu runs; estimate at %.3g ns per particle-step (one core)\n",
              plan.size(), cmd.nsPerParticleStep);
  std::printf("%-20s %6s %16s %10s\n", "group (run order)", "runs", "particle-steps", "CPU hours");
  for (const auto& g : e.groups)
    std::printf("%-20s %6d %16.4g %10.2f\n", g.check.c_str(), g.runs, g.particleSteps, g.cpuHours);
  std::printf("%-20s %6zu %16.4g %10.2f\n", "total", plan.size(), e.particleSteps, e.cpuHours);
  std::vector<coupling::PaperRunSpec> outstanding;
  for (const auto& s : plan)
    if (!coupling::readFinishedRun(cmd.out, s)) outstanding.push_back(s);
  if (outstanding.size() < plan.size()) {
    const auto left = coupling::estimateCampaign(outstanding, cmd.nsPerParticleStep);
    std::printf("finished in %s: %zu of %zu runs; outstanding %.4g particle-steps, %.2f CPU hours\n",
                cmd.out.c_str(), plan.size() - outstanding.size(), plan.size(), left.particleSteps,
                left.cpuHours);
  }
}
}  // namespace

void registerValidate(CLI::App& app) {
  auto cmd = std::make_shared<ValidateCommand>();
  auto* sub = app.add_subcommand(
      "validate", "run the validation suite against the paper; DIR/summary.json per check");
  sub->add_flag("--quick", cmd->quick, "only the quick checks (a few CPU minutes)");
  sub->add_flag("--paper", cmd->paper,
                "the campaign at the paper's parameters (resumable; a rerun skips finished runs)");
  sub->add_flag("--dry-run", cmd->dryRun,
                "with --paper: print the runs' cost (and what --out has finished); run nothing");
  sub->add_option("--workers", cmd->workers, "with --paper: runs side by side, each on one thread")
      ->capture_default_str();
  sub->add_option("--ns-per-particle-step", cmd->nsPerParticleStep,
                  "with --paper --dry-run: the single-core speed the estimate assumes")
      ->capture_default_str();
  sub->add_flag("--quiet", cmd->quiet, "no progress lines on stderr");
  sub->add_option("--out", cmd->out, "output directory")->capture_default_str();
  sub->add_option("--only", cmd->only, "run only these checks (names as in summary.json)")
      ->delimiter(',');
  sub->callback([cmd]() {
    if (!cmd->paper) {
      if (cmd->dryRun) throw std::invalid_argument("validate --dry-run needs --paper");
      coupling::OutputFolder folder(cmd->out, {"summary.json"});
      const auto summary = runStaged(folder, false, [&](const std::string& staging) {
        return coupling::runValidation(staging, cmd->quick, !cmd->quiet, cmd->only);
      });
      std::printf("validate: %d of %d checks pass (%.0f CPU s); %s/summary.json\n",
                  summary["passed"].get<int>(), summary["total"].get<int>(),
                  summary["cpu_seconds"].get<double>(), cmd->out.c_str());
      return;
    }
    if (cmd->quick) throw std::invalid_argument("validate --quick and --paper are exclusive: give one");
    if (cmd->workers < 1 || cmd->workers > 256)
      throw std::invalid_argument(
          fmt::format("validate --workers {} is outside the allowed range [1, 256]", cmd->workers));
    if (!(cmd->nsPerParticleStep > 0))
      throw std::invalid_argument(fmt::format(
          "validate --ns-per-particle-step {} must be positive", cmd->nsPerParticleStep));
    if (cmd->dryRun) {
      dryRun(*cmd);
      return;
    }
    // the campaign resumes run by run in its own folder: locked against a second campaign
    const coupling::OutputFolder folder(cmd->out, {"summary.json"});
    particle::installInterruptHandlers();  // each running run checkpoints and stops
    coupling::CampaignOptions o;
    o.dir = cmd->out;
    o.workers = cmd->workers;
    o.progress = !cmd->quiet;
    o.only = cmd->only;
    const auto summary = coupling::runPaperCampaign(o);
    std::printf("validate --paper: %zu of %zu runs finished; %d pass, %d fail, %d pending; %s/summary.json\n",
                summary["runs_finished"].get<std::size_t>(), summary["runs_planned"].get<std::size_t>(),
                summary["passed"].get<int>(), summary["failed"].get<int>(),
                summary["pending"].get<int>(), cmd->out.c_str());
  });
}

}  // namespace rheoband::cli
