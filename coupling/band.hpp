#pragma once
// Large runs with band analysis: at each rate of band.rates an independent run (rates side by
// side on the cores), or with ramp.rates one run through the rates in turn (hysteresis).
// Velocity, local-rate, density, stress and z profiles over strain windows; the tanh-pair band
// fit per window (band centre over time) and of the centred mean profile (widths, interface).
#include <string>
#include <vector>

#include "coupling/scene.hpp"
#include "coupling/summary.hpp"

namespace rheoband::coupling {

Json runBand(const Scene& scene, const std::string& outDir, bool fresh);

}  // namespace rheoband::coupling
