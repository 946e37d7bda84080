#pragma once
// Progress on stderr: one rewritten line on a terminal, plain periodic lines otherwise.
#include <chrono>
#include <string>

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

}  // namespace rheoband::particle
