#pragma once
// SIGINT and SIGTERM as a request to stop cleanly. The handler only records the signal; a shear
// run polls it at every step boundary where it can stop, writes a checkpoint, closes its files and
// throws Interrupted, so the rerun of the same command resumes to the same bits.
#include <stdexcept>

namespace rheoband::particle {

// Installs the recording handler for SIGINT and SIGTERM (idempotent).
void installInterruptHandlers();

// The signal received (SIGINT or SIGTERM), or 0.
int interruptSignal();

// For tests: as if `signal` had been received (0 clears it).
void setInterruptSignal(int signal);

class Interrupted : public std::runtime_error {
 public:
  Interrupted(int signal, long long step);
  int signal;
  long long step;  // the step of the checkpoint written
};

}  // namespace rheoband::particle
