#pragma once
// Progress on stderr: one rewritten line on a terminal, plain periodic lines otherwise.
#include <chrono>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace rheoband::particle {

class Progress {
 public:
  Progress(std::string label, long long totalSteps, bool enabled);
  void update(long long step, double strain, double stress);
  void finish();

 private:
  std::string label_;
  long long total_;
  bool enabled_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_;
  long long startStep_ = -1;
};

// Progress of several runs side by side (thread-safe): plain lines "LABEL: P % of S steps (R of
// K runs done), E s elapsed, ETA T s" whenever the steps done by all runs pass the next tenth of
// their total, or `interval` seconds after the last line, and one at the end. The ETA is the
// elapsed time scaled by the steps left over the steps done since each run reported its start.
class EnsembleProgress {
 public:
  using Clock = std::function<double()>;              // seconds
  using Sink = std::function<void(const std::string&)>;  // one line, without its newline
  EnsembleProgress(std::string label, std::vector<long long> totalSteps, bool enabled,
                   double interval = 30.0, Clock clock = {}, Sink sink = {});
  // Run `run` has done `steps` of its protocol; its first call marks where it started.
  void update(std::size_t run, long long steps);

 private:
  std::string label_;
  std::vector<long long> total_, done_, start_;
  std::vector<bool> started_;
  bool enabled_;
  double interval_;
  Clock clock_;
  Sink sink_;
  std::mutex lock_;
  double startTime_ = 0.0, lastLine_ = 0.0;
  long long sumTotal_ = 0;
  int nextTenth_ = 1;
  bool finished_ = false;
};

}  // namespace rheoband::particle
