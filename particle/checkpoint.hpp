#pragma once
// Checkpoints: the complete dynamical state (positions, velocities, forces of the last
// evaluation, unwrapping shifts, strain, step) plus the time series sampled so far and the text
// of the scene that made them. Written to a temporary file, synced and renamed, so a crash never
// leaves a broken checkpoint; a failed write (a full disk) removes the temporary file and throws.
// A checkpoint carries a format version, the hash of its scene and a checksum over everything
// (FNV-1a 64: a dozen lines, no library, any single changed byte always changes it, and other
// damage escapes it with odds of 2^-64; it guards against accidents, not against tampering). The
// reader checks every length against the file and validates the content (sizes, ids a
// permutation of 0..n-1, finite values, step >= 0) before anything uses it: a damaged checkpoint
// is a one-line std::invalid_argument naming the file, never used and never a crash. Because every force is summed in a fixed order (see neighbor_list.hpp), a
// run resumed from a checkpoint continues bit for bit as the uninterrupted run.
#include <cstdint>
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
Checkpoint readCheckpoint(const std::string& path);  // throws std::invalid_argument if damaged
std::uint64_t sceneHash(const std::string& scene);   // the hash stored with the scene

}  // namespace rheoband::particle
