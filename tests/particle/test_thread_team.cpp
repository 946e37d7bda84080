// The engine's thread team (particle/thread_team.hpp) and the balancing of thread ranges
// (particle/pair_forces.hpp): each index runs once on its own thread, a barrier orders the
// writes before it against the reads after it, an exception reaches the caller, and the ranges
// settle at the shares that make known speeds take equal times.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "particle/pair_forces.hpp"
#include "particle/thread_team.hpp"

namespace rheoband::particle {
namespace {

TEST(ThreadTeam, RunsEveryIndexOnceEachOnItsOwnThread) {
  ThreadTeam team;
  for (int threads : {1, 2, 5, 3}) {  // the team grows and is reused with fewer threads
    std::array<std::thread::id, 8> ids{};
    std::array<int, 8> calls{};
    team.run(threads, [&](std::size_t t) {
      ids[t] = std::this_thread::get_id();
      ++calls[t];
    });
    const auto count = static_cast<std::size_t>(threads);
    EXPECT_EQ(ids[0], std::this_thread::get_id()) << "thread 0 is the caller";
    EXPECT_EQ(std::set<std::thread::id>(ids.begin(), ids.begin() + threads).size(), count);
    for (std::size_t t = 0; t < calls.size(); ++t) EXPECT_EQ(calls[t], t < count ? 1 : 0);
  }
}

TEST(ThreadTeam, BarrierOrdersTheWritesBeforeItAgainstTheReadsAfterIt) {
  ThreadTeam team;
  constexpr int kThreads = 3, kRounds = 500;
  std::vector<long> slot(kThreads, 0);
  std::atomic<int> wrong{0};
  for (int round = 0; round < kRounds; ++round) {
    team.run(kThreads, [&](std::size_t t) {
      slot[t] = round * 10 + static_cast<long>(t);  // plain writes: the barrier orders them
      team.barrier();
      long sum = 0;
      for (long v : slot) sum += v;
      if (sum != kThreads * round * 10 + 3) ++wrong;  // 0 + 1 + 2
      team.barrier();  // nobody writes the next round's value before all have read
    });
  }
  EXPECT_EQ(wrong.load(), 0);
}

TEST(ThreadTeam, RethrowsTheExceptionOfABody) {
  ThreadTeam team;
  EXPECT_THROW(team.run(2, [](std::size_t t) {
    if (t == 1) throw std::runtime_error("worker");
  }), std::runtime_error);
  int ran = 0;  // and the team still works
  team.run(2, [&](std::size_t t) {
    if (t == 0) ran = 1;
  });
  EXPECT_EQ(ran, 1);
}

TEST(ThreadTeam, EachCallingThreadHasItsOwnTeam) {
  ThreadTeam* mine = &teamOfThisThread();
  ThreadTeam* other = nullptr;
  std::thread([&] { other = &teamOfThisThread(); }).join();
  EXPECT_NE(mine, other);
  EXPECT_EQ(mine, &teamOfThisThread());
}

// CPU time of this process's threads other than the caller, in clock ticks (from /proc).
long otherThreadsTicks() {
  const std::string self = std::to_string(gettid());
  long ticks = 0;
  for (const auto& entry : std::filesystem::directory_iterator("/proc/self/task")) {
    if (entry.path().filename() == self) continue;
    std::string text;
    if (std::FILE* stat = std::fopen((entry.path() / "stat").c_str(), "r")) {
      char line[1024] = {};
      if (std::fgets(line, sizeof(line), stat) != nullptr) text = line;
      std::fclose(stat);
    }
    if (text.find(')') == std::string::npos) continue;  // the thread has just ended
    // fields after the command name in parentheses: state is field 3, utime 14, stime 15
    std::istringstream rest(text.substr(text.rfind(')') + 2));
    std::string field;
    long utime = 0, stime = 0;
    for (int k = 3; k <= 15 && rest >> field; ++k) {
      if (k == 14) utime = std::stol(field);
      if (k == 15) stime = std::stol(field);
    }
    ticks += utime + stime;
  }
  return ticks;
}

TEST(ThreadTeam, IdleWorkersSleepInsteadOfSpinning) {
  // A worker that spun while idle would take a core from another run of a flow curve.
  ThreadTeam team;
  team.run(2, [](std::size_t) {});
  const long before = otherThreadsTicks();
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  const long used = otherThreadsTicks() - before;
  const long ticksPerSecond = sysconf(_SC_CLK_TCK);
  EXPECT_LT(used, ticksPerSecond / 10) << "the idle worker used " << used << " ticks in 0.4 s";
}

TEST(ThreadRanges, SettleWhereKnownSpeedsTakeEqualTimes) {
  ThreadRanges ranges;
  const std::size_t n = 20000;
  ranges.prepare(n, 2);
  EXPECT_EQ(ranges.end(0), n / 2);
  const double speed[2] = {3.0, 1.0};  // thread 0 three times as fast: it should own 3/4
  for (int pass = 0; pass < 200; ++pass) {
    for (std::size_t t = 0; t < 2; ++t) {
      ranges.time(t) = static_cast<double>(ranges.end(t) - ranges.begin(t)) / speed[t];
    }
    ranges.rebalance();
  }
  EXPECT_EQ(ranges.end(0), 15000u);  // 3/4 of n, a multiple of 8
  EXPECT_EQ(ranges.end(1), n);
}

}  // namespace
}  // namespace rheoband::particle
