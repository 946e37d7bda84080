// Progress of runs side by side: with a clock the test sets, a line comes when all runs together
// pass the next tenth of their steps (one line however many tenths a report passes), or 30 s after
// the last line, and at the end; the ETA is the elapsed time scaled by the steps left over the
// steps done since the runs started (a resumed run's earlier steps do not count as fast work).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "particle/progress.hpp"

namespace rheoband::particle {
namespace {

struct Fixture {
  double now = 0.0;
  std::vector<std::string> lines;
  EnsembleProgress make(std::vector<long long> totals, bool enabled = true) {
    return EnsembleProgress("band", std::move(totals), enabled, 30.0, [this]() { return now; },
                            [this](const std::string& l) { lines.push_back(l); });
  }
};

TEST(EnsembleProgress, LinesAtEachTenthAfterThirtySecondsAndAtTheEndWithTheirEta) {
  Fixture f;
  auto p = f.make({100, 300});
  p.update(0, 0);
  p.update(1, 0);
  EXPECT_TRUE(f.lines.empty());
  f.now = 10;
  p.update(0, 40);  // 10 %: 10 s for 40 steps, 360 left
  ASSERT_EQ(f.lines.size(), 1u);
  EXPECT_EQ(f.lines[0], "band: 10 % of 400 steps (0 of 2 runs done), 10 s elapsed, ETA 90 s");
  f.now = 12;
  p.update(0, 50);  // 12.5 %: no line
  EXPECT_EQ(f.lines.size(), 1u);
  f.now = 20;
  p.update(1, 70);  // 30 %: passes two tenths, one line; 20 s x 280 / 120
  ASSERT_EQ(f.lines.size(), 2u);
  EXPECT_EQ(f.lines[1], "band: 30 % of 400 steps (0 of 2 runs done), 20 s elapsed, ETA 47 s");
  f.now = 49;
  p.update(1, 75);  // 29 s after the last line: none
  EXPECT_EQ(f.lines.size(), 2u);
  f.now = 51;
  p.update(1, 80);  // 31 s after it: a line by time (32.5 %)
  ASSERT_EQ(f.lines.size(), 3u);
  EXPECT_EQ(f.lines[2], "band: 32 % of 400 steps (0 of 2 runs done), 51 s elapsed, ETA 106 s");
  f.now = 60;
  p.update(0, 100);
  p.update(1, 300);
  ASSERT_EQ(f.lines.size(), 5u);  // 45 % (the first run done), then the end
  EXPECT_EQ(f.lines[3], "band: 45 % of 400 steps (1 of 2 runs done), 60 s elapsed, ETA 73 s");
  EXPECT_EQ(f.lines[4], "band: 100 % of 400 steps (2 of 2 runs done), 60 s elapsed, ETA 0 s");
  p.update(1, 300);
  EXPECT_EQ(f.lines.size(), 5u);  // nothing after the end
}

TEST(EnsembleProgress, AResumedRunsEarlierStepsDoNotShortenTheEta) {
  Fixture f;
  auto p = f.make({1000});
  p.update(0, 500);  // resumed halfway: 50 % at once, no steps done yet here
  ASSERT_EQ(f.lines.size(), 1u);
  EXPECT_EQ(f.lines[0], "band: 50 % of 1000 steps (0 of 1 runs done), 0 s elapsed, ETA unknown");
  f.now = 10;
  p.update(0, 600);  // 100 steps in 10 s, 400 left
  ASSERT_EQ(f.lines.size(), 2u);
  EXPECT_EQ(f.lines[1], "band: 60 % of 1000 steps (0 of 1 runs done), 10 s elapsed, ETA 40 s");
}

TEST(EnsembleProgress, DisabledPrintsNothing) {
  Fixture f;
  auto p = f.make({10}, false);
  p.update(0, 0);
  p.update(0, 10);
  EXPECT_TRUE(f.lines.empty());
}

}  // namespace
}  // namespace rheoband::particle
