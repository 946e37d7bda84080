#include "particle/interrupt.hpp"

#include <csignal>

#include <fmt/format.h>

namespace rheoband::particle {

namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void recordSignal(int signal) { g_signal = signal; }

}  // namespace

void installInterruptHandlers() {
  struct sigaction action {};
  action.sa_handler = recordSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int interruptSignal() { return g_signal; }

void setInterruptSignal(int signal) { g_signal = signal; }

Interrupted::Interrupted(int sig, long long atStep)
    : std::runtime_error(
          fmt::format("interrupted at step {}; rerun the same command to resume", atStep)),
      signal(sig),
      step(atStep) {}

}  // namespace rheoband::particle
