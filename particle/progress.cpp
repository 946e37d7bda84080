#include "particle/progress.hpp"

#include <cstdio>
#include <numeric>
#include <utility>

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

EnsembleProgress::EnsembleProgress(std::string label, std::vector<long long> totalSteps, bool enabled,
                                   double interval, Clock clock, Sink sink)
    : label_(std::move(label)),
      total_(std::move(totalSteps)),
      done_(total_.size(), 0),
      start_(total_.size(), 0),
      started_(total_.size(), false),
      enabled_(enabled),
      interval_(interval),
      clock_(std::move(clock)),
      sink_(std::move(sink)) {
  if (!clock_) {
    const auto origin = std::chrono::steady_clock::now();
    clock_ = [origin]() {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - origin).count();
    };
  }
  if (!sink_) {
    sink_ = [](const std::string& line) {
      std::fprintf(stderr, "%s\n", line.c_str());
      std::fflush(stderr);
    };
  }
  sumTotal_ = std::accumulate(total_.begin(), total_.end(), 0LL);
  startTime_ = lastLine_ = clock_();
}

void EnsembleProgress::update(std::size_t run, long long steps) {
  if (!enabled_ || run >= total_.size()) return;
  const std::lock_guard<std::mutex> guard(lock_);
  if (!started_[run]) {
    started_[run] = true;
    start_[run] = steps;
  }
  done_[run] = steps;
  const long long done = std::accumulate(done_.begin(), done_.end(), 0LL);
  const long long fresh = done - std::accumulate(start_.begin(), start_.end(), 0LL);
  const double now = clock_();
  const bool complete = done >= sumTotal_;
  const bool tenth = sumTotal_ > 0 && 10 * done >= static_cast<long long>(nextTenth_) * sumTotal_;
  if (finished_ || !(tenth || complete || now - lastLine_ >= interval_)) return;
  while (nextTenth_ <= 10 && 10 * done >= static_cast<long long>(nextTenth_) * sumTotal_) ++nextTenth_;
  lastLine_ = now;
  finished_ = complete;
  std::size_t runsDone = 0;
  for (std::size_t k = 0; k < total_.size(); ++k) runsDone += done_[k] >= total_[k] ? 1 : 0;
  const double elapsed = now - startTime_;
  const double percent = sumTotal_ > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(sumTotal_) : 100.0;
  std::string eta = "unknown";
  if (complete) {
    eta = "0 s";
  } else if (fresh > 0) {
    char text[32];
    std::snprintf(text, sizeof text, "%.0f s", elapsed * static_cast<double>(sumTotal_ - done) / static_cast<double>(fresh));
    eta = text;
  }
  char line[256];
  std::snprintf(line, sizeof line, "%s: %.0f %% of %lld steps (%zu of %zu runs done), %.0f s elapsed, ETA %s",
                label_.c_str(), percent, sumTotal_, runsDone, total_.size(), elapsed, eta.c_str());
  sink_(line);
}

}  // namespace rheoband::particle
