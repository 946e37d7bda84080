#pragma once
// Checkpoints: the complete dynamical state (positions, velocities, forces of the last
// evaluation, unwrapping shifts, strain, step) plus the time series sampled so far and the text
// of the scene that made them. Written to a temporary file and renamed, so a crash never leaves a
// broken checkpoint. Because every force is summed in a fixed order (see neighbor_list.hpp), a
// run resumed from a checkpoint continues bit for bit as the uninterrupted run.
#include <string>

#include "particle/state.hpp"
#include "particle/time_series.hpp"

namespace rheoband::particle {

struct Checkpoint {
  std::string scene;   // resolved scene text; a resume must match it
  std::string stage;   // protocol-specific position (e.g. a ramp index)
  long long step = 0;
  double strain = 0.0;
  double rate = 0.0;
  ParticleState state;
  TimeSeries series;
};

void writeCheckpoint(const std::string& path, const Checkpoint& c);
Checkpoint readCheckpoint(const std::string& path);  // throws std::invalid_argument if corrupt

}  // namespace rheoband::particle
