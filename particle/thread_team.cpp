#include "particle/thread_team.hpp"

namespace rheoband::particle {

namespace {
// How long a waiting thread spins before it sleeps: longer than the serial part between the
// passes of a step, short enough not to keep a core from another run for long.
constexpr auto kSpinTime = std::chrono::microseconds(50);

inline void cpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}
}  // namespace

void ThreadTeam::waitWhileEqual(const std::atomic<std::uint32_t>& value, std::uint32_t old) {
  const auto until = std::chrono::steady_clock::now() + kSpinTime;
  do {
    for (int k = 0; k < 64; ++k) {
      if (value.load(std::memory_order_acquire) != old) return;
      cpuRelax();
    }
  } while (std::chrono::steady_clock::now() < until);
  while (value.load(std::memory_order_acquire) == old) value.wait(old, std::memory_order_acquire);
}

ThreadTeam::~ThreadTeam() {
  if (workers_.empty()) return;
  stopping_ = true;
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadTeam::dispatch(int threads, Call call, void* context) {
  const auto count = static_cast<std::size_t>(threads);
  while (workers_.size() + 1 < count) {
    const std::size_t index = workers_.size() + 1;
    const std::uint32_t seen = generation_.load(std::memory_order_relaxed);
    workers_.emplace_back([this, index, seen] { workerLoop(index, seen); });
  }
  errors_.assign(count, nullptr);
  call_ = call;
  context_ = context;
  threads_ = threads;
  running_.store(static_cast<std::uint32_t>(workers_.size()), std::memory_order_relaxed);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();  // (no system call unless a worker sleeps)
  execute(0);
  for (std::uint32_t left = running_.load(std::memory_order_acquire); left != 0;
       left = running_.load(std::memory_order_acquire)) {
    waitWhileEqual(running_, left);
  }
  for (const auto& error : errors_) {
    if (error) std::rethrow_exception(error);
  }
}

void ThreadTeam::execute(std::size_t t) {
  try {
    call_(context_, t);
  } catch (...) {
    errors_[t] = std::current_exception();
  }
}

void ThreadTeam::workerLoop(std::size_t index, std::uint32_t seen) {
  for (;;) {
    waitWhileEqual(generation_, seen);
    ++seen;  // the caller starts no run before every worker has finished the last one
    if (stopping_) return;
    if (index < static_cast<std::size_t>(threads_)) execute(index);
    if (running_.fetch_sub(1, std::memory_order_acq_rel) == 1) running_.notify_one();
  }
}

void ThreadTeam::barrier() {
  const auto count = static_cast<std::uint32_t>(threads_);
  if (count <= 1) return;
  const std::uint32_t generation = barrierGeneration_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == count) {
    arrived_.store(0, std::memory_order_relaxed);
    barrierGeneration_.fetch_add(1, std::memory_order_release);
    barrierGeneration_.notify_all();
  } else {
    waitWhileEqual(barrierGeneration_, generation);
  }
}

ThreadTeam& teamOfThisThread() {
  thread_local ThreadTeam team;
  return team;
}

}  // namespace rheoband::particle
