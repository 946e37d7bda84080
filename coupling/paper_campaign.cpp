#include "coupling/paper_campaign.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "coupling/flowcurve.hpp"
#include "coupling/output_folder.hpp"
#include "coupling/paper_checks.hpp"
#include "coupling/particle_scene.hpp"
#include "particle/interrupt.hpp"

namespace rheoband::coupling {

namespace fs = std::filesystem;

namespace {

constexpr double kPaperU = 2e-4;
constexpr double kCollapseU = 7e-4;
constexpr double kPaperPhis[] = {0.65, 0.70, 0.75, 0.80, 0.82, 0.84, 0.86, 0.88};
// Half-decade grid of the flow curves; 1e-6 and 3e-6 are added at phi 0.70 and 0.82.
constexpr double kFlowRates[] = {1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2, 3e-2, 1e-1};
constexpr double kLowRates[] = {1e-6, 3e-6};
constexpr double kLowRatePhis[] = {0.70, 0.82};
constexpr double kCollapsePhi = 0.75;
// The claims about phi < phi_J are judged at phi <= 0.82; 0.84 lies within 0.003 of phi_J.
constexpr double kClearlyBelowPhiJ = 0.833;
constexpr double kBagnoldRates[] = {1e-3, 3e-3, 1e-2, 3e-2, 1e-1};
// The repulsive scan with a finer grid near phi_J = 0.843; 1e-4 shows whether 1e-5 is the
// yield limit.
constexpr double kJammingPhis[] = {0.80, 0.82, 0.83, 0.835, 0.84, 0.845, 0.85, 0.86, 0.88, 0.90};
constexpr double kJammingRates[] = {1e-5, 1e-4};

// The paper's windows: 2 + 6 at large phi, 5-10 + 10-15 at small phi (the lower ends here).
void setWindow(PaperRunSpec& s) {
  const bool large = s.phi >= 0.80;
  s.transientStrain = large ? 2.0 : 5.0;
  s.measureStrain = large ? 6.0 : 10.0;
}

bool sameValue(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); }

std::string readText(const std::string& path) {
  std::ifstream in(path);
  if (!in) return {};
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

MeasuredValue valueOf(const Json& summary, const char* key) {
  const Json& v = summary.at(key);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {v.at("mean").is_number() ? v.at("mean").get<double>() : nan,
          v.at("sem").is_number() ? v.at("sem").get<double>() : nan};
}

ParticleScene particleSceneOf(const PaperRunSpec& s) {
  ParticleScene ps;
  ps.system.n = s.n;
  ps.system.phi = s.phi;
  ps.system.u = s.u;
  ps.system.damping = s.damping;
  ps.system.seed = s.seed;
  ps.integrator.dt = s.dt;
  ps.integrator.threads = 1;
  ps.rates = {s.rate};
  ps.transientStrain = s.transientStrain;
  ps.measureStrain = s.measureStrain;
  ps.checkpointSeconds = 60.0;
  ps.progress = false;
  particle::validate(ps.system, ps.integrator);
  return ps;
}

}  // namespace

std::string PaperRunSpec::key() const {
  return fmt::format("u{:.0e}_phi{:.4f}_rate{:.2e}_seed{}", u, phi, rate, seed);
}

std::string PaperRunSpec::sceneText() const {
  return fmt::format(
      "[system]\nn = {}\nphi = {:.17g}\nu = {:.17g}\ndamping = {:.17g}\nseed = {}\n"
      "[integrator]\ndt = {:.17g}\nthreads = 1\n"
      "[shear]\nrate = {:.17g}\ntransient_strain = {:.17g}\nmeasure_strain = {:.17g}\n",
      n, phi, u, damping, seed, dt, rate, transientStrain, measureStrain);
}

long long PaperRunSpec::steps() const {
  const particle::SystemParams defaults;
  return defaults.relaxSteps +
         particle::protocolSteps({{rate, transientStrain, measureStrain}}, dt);
}

double PaperRunSpec::particleSteps() const {
  return static_cast<double>(n) * static_cast<double>(steps());
}

const PaperRunResult* CampaignData::find(double phi, double u, double rate, std::uint64_t seed) const {
  for (const auto& r : finished) {
    if (sameValue(r.spec.phi, phi) && sameValue(r.spec.u, u) && sameValue(r.spec.rate, rate) &&
        r.spec.seed == seed)
      return &r;
  }
  return nullptr;
}

std::vector<PaperRunSpec> paperCampaign(double dt) {
  if (!(dt > 0)) throw std::invalid_argument(fmt::format("paper campaign: dt = {} must be positive", dt));
  // Every state point once, with the checks that read it.
  std::vector<PaperRunSpec> all;
  auto add = [&](double phi, double u, double rate, const std::string& check) {
    for (auto& s : all) {
      if (sameValue(s.phi, phi) && sameValue(s.u, u) && sameValue(s.rate, rate)) {
        if (std::find(s.checks.begin(), s.checks.end(), check) == s.checks.end()) s.checks.push_back(check);
        return;
      }
    }
    PaperRunSpec s;
    s.phi = phi;
    s.u = u;
    s.rate = rate;
    s.dt = dt;
    setWindow(s);
    s.checks = {check};
    all.push_back(s);
  };
  for (const double r : kBagnoldRates) add(0.65, 0.0, r, "bagnold");
  for (const double phi : kPaperPhis) {
    for (const double r : kFlowRates) {
      add(phi, kPaperU, r, "non_monotonic");
      add(phi, kPaperU, r, "mu_peak");
      if (phi < kClearlyBelowPhiJ) {
        if (r <= 3e-5) add(phi, kPaperU, r, "yield_below_phi_j");
        if (r == kFlowRates[0] || r == kFlowRates[std::size(kFlowRates) - 1])
          add(phi, kPaperU, r, "isostatic_z");
        if (r == kFlowRates[0]) add(phi, kPaperU, r, "energy_u2z");
      }
      if (phi == 0.65) add(phi, kPaperU, r, "negative_pressure");
      if (phi == kCollapsePhi) add(phi, kPaperU, r, "tau_a_collapse");
    }
  }
  for (const double r : kFlowRates) {
    const double scaled = r * kCollapseU / kPaperU;
    if (scaled <= 0.11) add(kCollapsePhi, kCollapseU, scaled, "tau_a_collapse");
  }
  for (const double phi : kJammingPhis)
    for (const double r : kJammingRates) add(phi, 0.0, r, "jamming");
  for (const double phi : kLowRatePhis) {
    for (const double r : kLowRates) add(phi, kPaperU, r, "low_rate_plateau");
    add(phi, kPaperU, kFlowRates[0], "low_rate_plateau");
  }

  // Run order: repeatedly the check whose outstanding runs cost the fewest particle-steps, its
  // runs cheapest first, so that a partial campaign has verdicts for as many checks as possible.
  std::vector<PaperRunSpec> ordered;
  std::vector<bool> taken(all.size(), false);
  while (ordered.size() < all.size()) {
    std::map<std::string, double> cost;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (taken[i]) continue;
      for (const auto& c : all[i].checks) cost[c] += all[i].particleSteps();
    }
    const auto best = std::min_element(cost.begin(), cost.end(),
                                       [](const auto& a, const auto& b) { return a.second < b.second; });
    std::vector<std::size_t> next;
    for (std::size_t i = 0; i < all.size(); ++i) {
      if (!taken[i] && std::find(all[i].checks.begin(), all[i].checks.end(), best->first) != all[i].checks.end())
        next.push_back(i);
    }
    std::stable_sort(next.begin(), next.end(), [&](std::size_t a, std::size_t b) {
      return all[a].particleSteps() < all[b].particleSteps();
    });
    for (const std::size_t i : next) {
      taken[i] = true;
      all[i].group = best->first;
      ordered.push_back(all[i]);
    }
  }
  return ordered;
}

CampaignEstimate estimateCampaign(const std::vector<PaperRunSpec>& runs, double nsPerParticleStep) {
  CampaignEstimate e;
  for (const auto& r : runs) {
    const std::string& group = r.group;
    auto it = std::find_if(e.groups.begin(), e.groups.end(), [&](const auto& g) { return g.check == group; });
    if (it == e.groups.end()) {
      e.groups.push_back({group, 0, 0.0, 0.0});
      it = std::prev(e.groups.end());
    }
    it->runs += 1;
    it->particleSteps += r.particleSteps();
    e.particleSteps += r.particleSteps();
  }
  for (auto& g : e.groups) g.cpuHours = g.particleSteps * nsPerParticleStep * 1e-9 / 3600.0;
  e.cpuHours = e.particleSteps * nsPerParticleStep * 1e-9 / 3600.0;
  return e;
}

PaperRunResult runResultFromJson(const PaperRunSpec& spec, const Json& summary) {
  PaperRunResult r;
  r.spec = spec;
  r.stress = valueOf(summary, "stress_xy");
  r.pressure = valueOf(summary, "pressure");
  r.energy = valueOf(summary, "energy_per_particle");
  r.z = valueOf(summary, "z");
  r.zRep = valueOf(summary, "z_rep");
  r.zAtt = valueOf(summary, "z_att");
  r.mu = valueOf(summary, "mu");
  r.stationary = summary.value("stationary", true);
  r.wallSeconds = summary.value("wall_seconds", 0.0);
  r.steps = summary.value("steps", 0LL);
  return r;
}

std::optional<PaperRunResult> readFinishedRun(const std::string& dir, const PaperRunSpec& spec) {
  const fs::path runDir = fs::path(dir) / "runs" / spec.key();
  if (!fs::exists(runDir / "summary.json")) return std::nullopt;
  if (readText((runDir / "scene.toml").string()) != spec.sceneText()) return std::nullopt;
  try {
    return runResultFromJson(spec, readJsonFile((runDir / "summary.json").string()));
  } catch (const std::exception&) {
    return std::nullopt;  // an incomplete or foreign file: the run is not finished
  }
}

Json paperSummary(const std::string& dir, const std::vector<PaperRunSpec>& plan) {
  CampaignData data;
  data.planned = plan;
  double wall = 0.0, particleSteps = 0.0;
  for (const auto& spec : plan) {
    if (auto r = readFinishedRun(dir, spec)) {
      wall += r->wallSeconds;
      particleSteps += spec.particleSteps();
      data.finished.push_back(*r);
    }
  }
  const std::vector<PaperCheck> checks = runPaperChecks(data);
  Json summary;
  summary["command"] = "validate --paper";
  summary["runs_planned"] = plan.size();
  summary["runs_finished"] = data.finished.size();
  summary["wall_seconds_finished"] = wall;  // each run on one core; CPU seconds when uncontended
  summary["particle_steps_finished"] = particleSteps;
  int pass = 0, fail = 0, pending = 0;
  Json list = Json::array();
  for (const auto& c : checks) {
    pass += c.verdict == Verdict::Pass;
    fail += c.verdict == Verdict::Fail;
    pending += c.verdict == Verdict::Pending;
    list.push_back(paperCheckJson(c));
  }
  summary["passed"] = pass;
  summary["failed"] = fail;
  summary["pending"] = pending;
  summary["checks"] = list;
  Json runs = Json::array();
  for (const auto& r : data.finished) {
    auto ms = [](const MeasuredValue& v) { return meanSem(v.mean, v.sem); };
    runs.push_back(Json{{"key", r.spec.key()}, {"phi", r.spec.phi}, {"u", r.spec.u},
                        {"rate", r.spec.rate}, {"seed", r.spec.seed},
                        {"stress_xy", ms(r.stress)}, {"pressure", ms(r.pressure)},
                        {"energy_per_particle", ms(r.energy)}, {"z", ms(r.z)},
                        {"z_rep", ms(r.zRep)}, {"z_att", ms(r.zAtt)}, {"mu", ms(r.mu)},
                        {"stationary", r.stationary}, {"wall_seconds", r.wallSeconds}});
  }
  summary["runs"] = runs;
  return summary;
}

Json runPaperCampaign(const CampaignOptions& options) {
  const std::vector<PaperRunSpec> plan = options.plan.empty() ? paperCampaign() : options.plan;
  std::set<std::string> names;
  for (const auto& s : plan) names.insert(s.checks.begin(), s.checks.end());
  for (const auto& want : options.only) {
    if (!names.count(want)) {
      std::string allowed;
      for (const auto& n : names) allowed += (allowed.empty() ? "" : ", ") + n;
      throw std::invalid_argument(
          fmt::format("validate --paper --only {} is not a check; allowed: {}", want, allowed));
    }
  }
  std::vector<PaperRunSpec> todo;
  for (const auto& s : plan) {
    const bool wanted =
        options.only.empty() || std::any_of(s.checks.begin(), s.checks.end(), [&](const std::string& c) {
          return std::find(options.only.begin(), options.only.end(), c) != options.only.end();
        });
    if (wanted && !readFinishedRun(options.dir, s)) todo.push_back(s);
  }
  OutputFolder folder(options.dir, {"summary.json"});
  std::mutex lock;
  auto publish = [&]() {
    const Json summary = paperSummary(options.dir, plan);
    folder.writeJson("summary.json", summary);
    folder.commit();
    return summary;
  };
  Json summary = publish();
  if (options.progress)
    std::fprintf(stderr, "validate --paper: %zu runs planned, %zu to run (%d workers)\n", plan.size(),
                 todo.size(), options.workers);
  std::atomic<std::size_t> next{0};
  std::vector<std::string> errors;
  auto worker = [&]() {
    for (std::size_t k = next++; k < todo.size(); k = next++) {
      if (particle::interruptSignal() != 0) return;
      const PaperRunSpec& spec = todo[k];
      const fs::path runDir = fs::path(options.dir) / "runs" / spec.key();
      try {
        fs::create_directories(runDir);
        // A folder left by another scene (another dt, another window) starts afresh; a killed
        // run of this scene resumes from its checkpoint.
        if (readText((runDir / "scene.toml").string()) != spec.sceneText()) {
          fs::remove(runDir / "checkpoint.bin");
          fs::remove(runDir / "summary.json");
          std::ofstream(runDir / "scene.toml.tmp") << spec.sceneText();
          fs::rename(runDir / "scene.toml.tmp", runDir / "scene.toml");
        }
        SweepRun run;
        run.phi = spec.phi;
        run.rate = spec.rate;
        run.seed = spec.seed;
        run.dir = runDir.string();
        run.name = spec.key();
        runSweep(particleSceneOf(spec), {run}, 1, spec.sceneText(), false, "validate --paper");
      } catch (const std::exception& e) {
        const std::lock_guard<std::mutex> g(lock);
        if (particle::interruptSignal() == 0) {
          errors.push_back(e.what());
          std::fprintf(stderr, "validate --paper: run failed: %s\n", e.what());
        }
        continue;
      }
      const std::lock_guard<std::mutex> g(lock);
      try {
        summary = publish();
      } catch (const std::exception& e) {  // a failed write: stop taking runs
        errors.push_back(e.what());
        return;
      }
      if (options.progress)
        std::fprintf(stderr, "validate --paper: %zu of %zu runs finished; %d pass, %d fail, %d pending\n",
                     summary["runs_finished"].get<std::size_t>(), plan.size(),
                     summary["passed"].get<int>(), summary["failed"].get<int>(),
                     summary["pending"].get<int>());
    }
  };
  std::vector<std::thread> pool;
  const int workers = std::max(1, std::min<int>(options.workers, static_cast<int>(todo.size())));
  for (int w = 0; w < workers && !todo.empty(); ++w) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (particle::interruptSignal() != 0)  // main exits with 128 + signal
    throw std::runtime_error("validate --paper: the running runs wrote their checkpoints");
  if (!errors.empty())
    throw std::runtime_error(fmt::format("validate --paper: {} run(s) failed; first: {}", errors.size(),
                                         errors.front()));
  summary["runs_run_now"] = todo.size();
  return summary;
}

}  // namespace rheoband::coupling
