// A damaged checkpoint is refused with one message naming the file, never used and never a crash:
// a flipped byte, a truncated file, and checkpoints rewritten with a valid checksum but impossible
// content (a duplicate id, step -5, a NaN sample, id 1e8, another particle count). The intact one
// resumes (bit-identity of a resumed run: test_reproducibility.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include <unistd.h>

#include "particle/checkpoint.hpp"
#include "particle/shear_run.hpp"

using namespace rheoband::particle;

namespace {

SystemParams system() {
  SystemParams p;
  p.n = 100;
  p.phi = 0.78;
  p.u = 0.05;
  p.seed = 3;
  p.relaxSteps = 100;
  return p;
}

class Checkpoints : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("rheoband_checkpoint_test_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    options_.stages = {{0.01, 0.1, 0.3}};
    options_.progress = false;
    options_.sampleEvery = 20;
    options_.checkpointPath = (dir_ / "checkpoint.bin").string();
    options_.checkpointEverySteps = 200;
    options_.checkpointSeconds = 1e9;
    options_.scene = "checkpoint test scene";
    options_.stopAfterSteps = 450;  // the last checkpoint at step 400, with 20 samples
    ASSERT_TRUE(runShear(system(), integrator_, options_).stopped);
    options_.stopAfterSteps = 0;
    std::ifstream in(options_.checkpointPath, std::ios::binary);
    std::ostringstream bytes;
    bytes << in.rdbuf();
    intact_ = bytes.str();
    ASSERT_GT(intact_.size(), 1000u);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  void writeBytes(const std::string& bytes) {
    std::ofstream(options_.checkpointPath, std::ios::binary | std::ios::trunc) << bytes;
  }
  // The resume is refused with std::invalid_argument naming the file and containing `reason`.
  void expectRefused(const std::string& reason) {
    try {
      runShear(system(), integrator_, options_);
      FAIL() << "a damaged checkpoint was used (" << reason << ")";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("checkpoint '" + options_.checkpointPath + "'"), std::string::npos) << what;
      EXPECT_NE(what.find(reason), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
  // Rewrites the checkpoint with a valid checksum around content changed by `edit`.
  void rewrite(const std::function<void(Checkpoint&)>& edit) {
    writeBytes(intact_);
    Checkpoint c = readCheckpoint(options_.checkpointPath);
    edit(c);
    writeCheckpoint(options_.checkpointPath, c);
  }

  std::filesystem::path dir_;
  IntegratorParams integrator_;
  ShearRunOptions options_;
  std::string intact_;
};

}  // namespace

TEST_F(Checkpoints, TheIntactCheckpointIsReadBackAndResumes) {
  const Checkpoint c = readCheckpoint(options_.checkpointPath);
  EXPECT_EQ(c.step, 400);
  EXPECT_EQ(c.state.size(), 100u);
  EXPECT_EQ(c.series.size(), 20u);
  EXPECT_EQ(c.scene, options_.scene);
  const auto resumed = runShear(system(), integrator_, options_);
  EXPECT_TRUE(resumed.resumed);
}

TEST_F(Checkpoints, AnyFlippedByteIsCaughtByTheChecksum) {
  // in the header's checksum, in the scene, in a stress sample near the end, in the middle
  for (const std::size_t at : {std::size_t{35}, std::size_t{60}, intact_.size() - 5, intact_.size() / 2}) {
    std::string bytes = intact_;
    bytes[at] = static_cast<char>(bytes[at] ^ 0x10);
    writeBytes(bytes);
    expectRefused("its checksum does not match its content");
  }
}

TEST_F(Checkpoints, ATruncatedOrExtendedFileIsRefused) {
  writeBytes(intact_.substr(0, intact_.size() - 8));
  expectRefused("payload bytes where the header says");
  writeBytes(intact_.substr(0, 20));
  expectRefused("not a rheoband checkpoint");
  writeBytes(intact_ + "junk");
  expectRefused("payload bytes where the header says");
  writeBytes("");
  expectRefused("not a rheoband checkpoint");
}

TEST_F(Checkpoints, ImpossibleContentWithAValidChecksumIsRefused) {
  rewrite([](Checkpoint& c) { c.state.id[7] = c.state.id[3]; });
  expectRefused("appears twice");
  rewrite([](Checkpoint& c) { c.step = -5; });
  expectRefused("step -5 is negative");
  rewrite([](Checkpoint& c) { c.series.values[0][4] = NAN; });
  expectRefused("a non-finite sample of stress_xy");
  rewrite([](Checkpoint& c) { c.state.id[2] = 100000000; });
  expectRefused("particle id 100000000 is outside [0, 100)");
  rewrite([](Checkpoint& c) { c.state.x[5] = INFINITY; });
  expectRefused("a non-finite x");
  rewrite([](Checkpoint& c) { c.state.vy.pop_back(); });
  expectRefused("particle arrays of 100 and 99 entries");
  rewrite([](Checkpoint& c) { c.series.time.pop_back(); });
  expectRefused("series of unequal length");
  rewrite([](Checkpoint& c) { c.state.x[9] = 1e6; });
  expectRefused("outside the box");
  rewrite([](Checkpoint& c) { c.stage = "stage=4 start=0"; });
  expectRefused("stage 4 starting at step 0");
}

TEST_F(Checkpoints, AnotherParticleCountOrSceneIsRefused) {
  SystemParams other = system();
  other.n = 120;
  try {
    runShear(other, integrator_, options_);
    FAIL() << "a checkpoint of 100 particles was used for 120";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("100 particles where system.n = 120"), std::string::npos) << e.what();
  }
  options_.scene = "another scene";
  expectRefused("belongs to a different scene");
}
