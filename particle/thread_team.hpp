#pragma once
// A team of threads for the two passes of every step (drift and forces). An OpenMP parallel
// region costs 2.8 µs to fork and join and an OpenMP barrier 1.35 µs on this 2-core machine
// (GOMP_SPINCOUNT = 30000), against 0.4 µs for a barrier on one shared counter; a step at
// N = 2e4 on two threads takes about 100 µs and has two regions and a barrier. The team's
// workers are started once and wait for work by spinning for a few tens of microseconds (a
// step's serial part is far shorter) and then sleeping on the counter (so an idle team does not
// steal the core from another run). The caller is thread 0. Each calling thread has its own
// team (teamOfThisThread), so runs side by side in one process never share one.
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <thread>
#include <type_traits>
#include <vector>

namespace rheoband::particle {

class ThreadTeam {
 public:
  ThreadTeam() = default;
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;
  ~ThreadTeam();

  // body(t) for t = 0 .. threads - 1, thread 0 on the caller; returns when all have returned.
  // An exception thrown by a body is rethrown here (the first one by thread index).
  template <class Body>
  void run(int threads, Body&& body) {
    if (threads <= 1) {
      threads_ = 1;  // (for barrier: no worker is running)
      body(std::size_t{0});
      return;
    }
    using Callable = std::remove_reference_t<Body>;
    auto call = [](void* context, std::size_t t) { (*static_cast<Callable*>(context))(t); };
    dispatch(threads, call, const_cast<void*>(static_cast<const void*>(&body)));
  }

  // Inside run: waits until every thread of the run has reached it.
  void barrier();

 private:
  using Call = void (*)(void*, std::size_t);
  void dispatch(int threads, Call call, void* context);
  void workerLoop(std::size_t index, std::uint32_t seen);
  void execute(std::size_t t);

  // wait until value != old: spin for a while, then sleep on the atomic
  static void waitWhileEqual(const std::atomic<std::uint32_t>& value, std::uint32_t old);

  // Every worker takes part in every run (those beyond the run's thread count with nothing to
  // do), and the caller waits for all of them: no worker can lag a run behind.
  std::vector<std::thread> workers_;  // worker k is thread k + 1
  std::vector<std::exception_ptr> errors_;
  Call call_ = nullptr;
  void* context_ = nullptr;
  int threads_ = 1;  // of the current run
  bool stopping_ = false;
  alignas(64) std::atomic<std::uint32_t> generation_{0};  // one more per run (and to stop)
  alignas(64) std::atomic<std::uint32_t> running_{0};     // threads still in the current run
  alignas(64) std::atomic<std::uint32_t> arrived_{0};     // at the barrier
  alignas(64) std::atomic<std::uint32_t> barrierGeneration_{0};
};

ThreadTeam& teamOfThisThread();

// body(t, begin, end) on the caller's team: [0, n) in equal contiguous ranges, one per thread
// (OpenMP's static schedule).
template <class Body>
void forEachRange(int threads, std::size_t n, Body&& body) {
  const auto count = static_cast<std::size_t>(threads < 1 ? 1 : threads);
  teamOfThisThread().run(threads, [&](std::size_t t) { body(t, n * t / count, n * (t + 1) / count); });
}

// What one thread of a pass reports (a flag and a number), a cache line each.
struct alignas(64) ThreadResult {
  int flag = 0;
  double value = 0.0;
};

}  // namespace rheoband::particle
