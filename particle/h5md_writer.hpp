#pragma once
// H5MD 1.1 output (h5md.nongnu.org): /h5md metadata, /particles/all with the box as a per-frame
// tilted cell (edge vectors a = (L, 0), b = (offset, L)) plus a Lees-Edwards module group
// (offset, direction, normal, as ESPResSo writes), /observables/<name>/{step,time,value}, and
// /parameters/scene (the resolved scene text). Files are written whole to a temporary name and
// renamed, so a reader never sees a broken file.
#include <functional>
#include <string>

#include <hdf5.h>

#include "particle/box.hpp"
#include "particle/state.hpp"
#include "particle/time_series.hpp"

namespace rheoband::particle {

struct H5mdContent {
  const TimeSeries* series = nullptr;
  const ParticleState* finalState = nullptr;  // optional last configuration (id order)
  const LeesEdwardsBox* box = nullptr;
  long long finalStep = 0;
  double finalTime = 0.0;
  double rate = 0.0;
  std::string scene;
};

// Throws std::runtime_error (one line naming the path and the reason) when the file cannot be
// written; no file, temporary or not, is left behind then.
void writeH5md(const std::string& path, const H5mdContent& content);

// The bytes of an HDF5 file that `write` fills (given the file id), built in memory. Every HDF5
// call is checked; a failure throws std::runtime_error. For writers that put the bytes on disk
// with replaceFileSynced (durable_file.hpp).
std::string h5fileImage(const std::function<void(hid_t)>& write);

// Reads one observable time series back (used by tests and the coupling).
std::vector<double> readH5mdObservable(const std::string& path, const std::string& name);

}  // namespace rheoband::particle
