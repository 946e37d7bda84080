// The campaign runner (coupling/paper_campaign.hpp) on a small plan: finished runs are skipped,
// a changed run starts afresh, an interrupted run resumes to the bits of an uninterrupted one.
#include <gtest/gtest.h>

#include <csignal>
#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "coupling/paper_campaign.hpp"
#include "particle/interrupt.hpp"

namespace rc = rheoband::coupling;
namespace fs = std::filesystem;

namespace {

rc::PaperRunSpec smallRun(double rate, double measure) {
  rc::PaperRunSpec s;
  s.n = 256;
  s.phi = 0.80;
  s.u = 2e-4;
  s.rate = rate;
  s.dt = 0.02;
  s.transientStrain = 0.1;
  s.measureStrain = measure;
  s.checks = {"bagnold"};
  s.group = "bagnold";
  return s;
}

rc::CampaignOptions optionsFor(const std::string& dir, std::vector<rc::PaperRunSpec> plan) {
  rc::CampaignOptions o;
  o.dir = dir;
  o.workers = 2;
  o.progress = false;
  o.plan = std::move(plan);
  return o;
}

std::string fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("rheoband_paper_campaign_" + name);
  fs::remove_all(dir);
  return dir.string();
}

}  // namespace

TEST(PaperCampaignRunner, ARerunSkipsFinishedRunsAndRedoesAChangedOne) {
  const std::string dir = fresh("skip");
  std::vector<rc::PaperRunSpec> plan = {smallRun(1e-2, 0.3), smallRun(3e-2, 0.3)};
  const rc::Json first = rc::runPaperCampaign(optionsFor(dir, plan));
  EXPECT_EQ(first["runs_finished"].get<int>(), 2);
  EXPECT_EQ(first["runs_run_now"].get<int>(), 2);
  const auto stamp = fs::last_write_time(fs::path(dir) / "runs" / plan[0].key() / "summary.json");

  const rc::Json second = rc::runPaperCampaign(optionsFor(dir, plan));
  EXPECT_EQ(second["runs_run_now"].get<int>(), 0);
  EXPECT_EQ(second["runs_finished"].get<int>(), 2);
  EXPECT_EQ(fs::last_write_time(fs::path(dir) / "runs" / plan[0].key() / "summary.json"), stamp);
  EXPECT_EQ(second["runs"], first["runs"]);

  plan[1].measureStrain = 0.4;  // same folder, another scene
  const rc::Json third = rc::runPaperCampaign(optionsFor(dir, plan));
  EXPECT_EQ(third["runs_run_now"].get<int>(), 1);
  EXPECT_EQ(third["runs_finished"].get<int>(), 2);
  EXPECT_NE(third["runs"][1]["stress_xy"], first["runs"][1]["stress_xy"]);
  fs::remove_all(dir);
}

TEST(PaperCampaignRunner, AnInterruptedRunResumesToTheBitsOfAnUninterruptedOne) {
  const std::vector<rc::PaperRunSpec> plan = {smallRun(1e-3, 6.0)};  // 3e5 steps, about a second
  const std::string whole = fresh("whole");
  const rc::Json reference = rc::runPaperCampaign(optionsFor(whole, plan));

  const std::string cut = fresh("cut");
  std::thread stopper([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    rheoband::particle::setInterruptSignal(SIGTERM);
  });
  bool interrupted = false;
  try {
    rc::runPaperCampaign(optionsFor(cut, plan));
  } catch (const std::runtime_error&) {
    interrupted = true;
  }
  stopper.join();
  rheoband::particle::setInterruptSignal(0);
  ASSERT_TRUE(interrupted);  // 100 ms is far less than 7.7e7 particle-steps take
  {
    EXPECT_TRUE(fs::exists(fs::path(cut) / "runs" / plan[0].key() / "checkpoint.bin"));
    EXPECT_FALSE(fs::exists(fs::path(cut) / "runs" / plan[0].key() / "summary.json"));
  }
  const rc::Json resumed = rc::runPaperCampaign(optionsFor(cut, plan));
  EXPECT_EQ(resumed["runs_finished"].get<int>(), 1);
  for (const char* key : {"stress_xy", "pressure", "energy_per_particle", "z", "mu"})
    EXPECT_EQ(resumed["runs"][0][key], reference["runs"][0][key]) << key;
  fs::remove_all(whole);
  fs::remove_all(cut);
}

TEST(PaperCampaignRunner, AnUnknownCheckNameIsRefused) {
  rc::CampaignOptions o = optionsFor(fresh("only"), {smallRun(1e-2, 0.3)});
  o.only = {"no_such_check"};
  try {
    rc::runPaperCampaign(o);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_check"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("allowed: bagnold"), std::string::npos);
  }
}
