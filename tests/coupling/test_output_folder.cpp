// OutputFolder's staging folder: seeded by hard links that the run replaces and never changes,
// committed entry by entry with the staged paths rewritten, and left alone by a run that fails.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "coupling/output_folder.hpp"
#include "coupling/summary.hpp"

namespace {

namespace fs = std::filesystem;
using rheoband::coupling::Json;
using rheoband::coupling::OutputFolder;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

ino_t inode(const fs::path& p) {
  struct stat st {};
  EXPECT_EQ(::stat(p.c_str(), &st), 0) << p;
  return st.st_ino;
}

class Staging : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("rheoband_staging_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    // a previous result: a summary, a run folder with its checkpoint, a figure
    write(dir_ / "summary.json", "{\"old\": true}\n");
    write(dir_ / "run_0" / "checkpoint.bin", "old checkpoint");
    write(dir_ / "figure.png", "old figure");
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Staging, SeedsAreHardLinksOfTheResultFilesOnly) {
  OutputFolder folder(dir_.string(), {"summary.json"});
  const fs::path staging = folder.stage(false);
  EXPECT_EQ(staging, dir_ / "run.partial");
  EXPECT_EQ(inode(staging / "summary.json"), inode(dir_ / "summary.json"));
  EXPECT_EQ(inode(staging / "run_0" / "checkpoint.bin"), inode(dir_ / "run_0" / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(staging / "figure.png"));  // not a file rheoband writes by renaming
  EXPECT_FALSE(fs::exists(staging / ".rheoband.lock"));
}

TEST_F(Staging, AFreshStageStartsEmpty) {
  OutputFolder folder(dir_.string(), {"summary.json"});
  const fs::path staging = folder.stage(true);
  EXPECT_TRUE(fs::is_empty(staging));
}

TEST_F(Staging, AnUncommittedRunLeavesThePreviousResultAndItsStagingFolder) {
  {
    OutputFolder folder(dir_.string(), {"summary.json"});
    const fs::path staging = folder.stage(false);
    rheoband::coupling::writeJsonFile(staging.string(), Json{{"new", true}});
    write(staging / "run_0" / "checkpoint.bin.tmp", "half");
    EXPECT_NE(folder.partialNote().find(staging.string()), std::string::npos) << folder.partialNote();
  }  // no commit: the run failed
  EXPECT_EQ(read(dir_ / "summary.json"), "{\"old\": true}\n");
  EXPECT_EQ(read(dir_ / "run_0" / "checkpoint.bin"), "old checkpoint");
  // the rerun resumes in the same staging folder, without the half-written file
  OutputFolder again(dir_.string(), {"summary.json"});
  const fs::path staging = again.stage(false);
  EXPECT_NE(read(staging / "summary.json").find("\"new\": true"), std::string::npos);
  EXPECT_FALSE(fs::exists(staging / "run_0" / "checkpoint.bin.tmp"));
}

TEST_F(Staging, ACommitMovesEveryEntryAndRewritesStagedPaths) {
  OutputFolder folder(dir_.string(), {"summary.json"});
  const fs::path staging = folder.stage(false);
  // the run replaces the seeded checkpoint (a rename, as every writer does) and adds files
  write(staging / "run_0" / "next.bin", "new checkpoint");
  fs::rename(staging / "run_0" / "next.bin", staging / "run_0" / "checkpoint.bin");
  write(staging / "run_1" / "shear.h5", "h5");
  const std::string profile = (staging / "run_1" / "shear.h5").string();
  rheoband::coupling::writeJsonFile(staging.string(),
                                    Json{{"file", profile}, {"folder", staging.string()},
                                         {"other", staging.string() + "x/y"}});
  folder.commitStage();
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_EQ(read(dir_ / "run_0" / "checkpoint.bin"), "new checkpoint");
  EXPECT_EQ(read(dir_ / "run_1" / "shear.h5"), "h5");
  EXPECT_EQ(read(dir_ / "figure.png"), "old figure");  // not staged: left as it was
  const Json summary = rheoband::coupling::readJsonFile((dir_ / "summary.json").string());
  EXPECT_EQ(summary["file"], (dir_ / "run_1" / "shear.h5").string());
  EXPECT_EQ(summary["folder"], dir_.string());
  EXPECT_EQ(summary["other"], staging.string() + "x/y");  // not a path inside the staging folder
}

TEST_F(Staging, TheSeededPreviousResultIsNeverChangedByTheRun) {
  const std::string before = read(dir_ / "summary.json");
  OutputFolder folder(dir_.string(), {"summary.json"});
  const fs::path staging = folder.stage(false);
  rheoband::coupling::writeJsonFile(staging.string(), Json{{"new", true}});  // replaced by rename
  EXPECT_NE(inode(staging / "summary.json"), inode(dir_ / "summary.json"));
  EXPECT_EQ(read(dir_ / "summary.json"), before);
}

}  // namespace
