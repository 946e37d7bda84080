#pragma once
// Large runs with band analysis: at each rate of band.rates an independent run (rates side by
// side on the cores), or with ramp.rates one run through the rates in turn (hysteresis).
// Velocity, local-rate, density, stress and z profiles over strain windows; the tanh-pair band
// fit per window (band centre over time) and of the centred mean profile (widths, interface).
#include <string>
#include <vector>

#include "coupling/particle_scene.hpp"
#include "coupling/scene.hpp"
#include "coupling/summary.hpp"
#include "particle/observables/band_analysis.hpp"
#include "particle/observables/flow_profiles.hpp"

namespace rheoband::coupling {

struct BandScene {
  ParticleScene particles;  // system.n replaced by band.n; strains by band.* (or the ramp's)
  std::vector<double> rates;
  bool ramp = false;
  std::size_t seeds = 1;  // independent runs per rate (or ramp), seeds system.seed, +1, ...
  int bins = 0;
  double windowStrain = 1.0;
  int cavityEvery = 10;  // profile samples per cavity sample (0: none)
  double cavityProbe = 0.5;
};

// The band.* and ramp.* keys over the particle sections, with their ranges.
BandScene readBandScene(const Scene& scene);

// One band point's analysis of its profiles: band (the tanh-pair fit of the centred profile and
// the band centre per window), band_threshold (the model-free fraction), band_density and the
// centred profile.
Json bandObservablesJson(const particle::FlowProfilesResult& profiles, const particle::BandResult& bands,
                         double length);

Json runBand(const Scene& scene, const std::string& outDir, bool fresh);

}  // namespace rheoband::coupling
