#include "particle/progress.hpp"

#include <cstdio>

#include <unistd.h>

namespace rheoband::particle {

Progress::Progress(std::string label, long long totalSteps, bool enabled)
    : label_(std::move(label)),
      total_(totalSteps),
      enabled_(enabled),
      terminal_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::update(long long step, double strain, double stress) {
  if (!enabled_) return;
  if (startStep_ < 0) startStep_ = step;
  const auto now = std::chrono::steady_clock::now();
  const double sinceLast = std::chrono::duration<double>(now - last_).count();
  if (sinceLast < (terminal_ ? 0.5 : 30.0)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double done = static_cast<double>(step - startStep_);
  const double eta = done > 0 ? elapsed * static_cast<double>(total_ - step) / done : 0.0;
  std::fprintf(stderr, "%s%s step %lld/%lld  strain %.3f  stress_xy %.4g  ETA %.0f s%s",
               terminal_ ? "\r" : "", label_.c_str(), step, total_, strain, stress, eta,
               terminal_ ? "   " : "\n");
  std::fflush(stderr);
}

void Progress::finish() {
  if (enabled_ && terminal_) std::fprintf(stderr, "\n");
}

}  // namespace rheoband::particle
