#pragma once
// The continuum prediction of `rheoband predict` at each rate of a continuum scene: the one-field
// model on a flow curve, or on a measured surface the two-field model, the one-field model or the
// automatic choice between them (docs/continuum.md). `predict` and `pipeline` call it.
#include <string>
#include <vector>

#include "coupling/continuum_scene.hpp"
#include "coupling/summary.hpp"

namespace rheoband::coupling {

// One rate's profile for profile.h5 (phi empty for a curve without density).
struct ProfileRow {
  double rate = 0.0, stress = 0.0;
  bool banded = false;
  std::vector<double> y, g, phi;
};

struct ContinuumPrediction {
  Json summary;                     // predict's summary.json without `scene` and `profile_file`
  std::vector<ProfileRow> profiles;  // one per rate
  std::vector<std::string> lines;    // one line per rate for stdout
};

ContinuumPrediction predictContinuum(const ContinuumScene& scene);

// profile.h5: /rate, /selected_stress, /banded (one entry per rate) and /profiles/NNN/{y, g}
// (and phi with the two-field model) with attributes rate, selected_stress, banded.
void writePredictionProfiles(const std::string& path, const std::vector<ProfileRow>& rows);

}  // namespace rheoband::coupling
