#pragma once
// summary.json fragments for particle runs (the keys of the design's contract).
#include "coupling/steady_state.hpp"
#include "coupling/summary.hpp"
#include "particle/observables/band_analysis.hpp"
#include "particle/observables/band_density.hpp"
#include "particle/shear_run.hpp"

namespace rheoband::coupling {

// stress_xy, stress_xy_virial, pressure, energy_per_particle, z, z_rep, z_att, mu, ... each as
// {"mean", "sem"}, plus steps, wall_seconds, ns_per_particle_step.
Json stageJson(const particle::StageResult& stage);

// stageJson of the stationary window, plus steady_start_strain, drift_sigma and stationary.
Json steadyJson(const SteadyWindow& window);

// A tanh-pair band fit: banded, converged, rate_low, rate_high, fraction_high (fluid) and
// fraction_low (solid), interface_width, centre (each {"mean", "sem"}), chi2, dof.
Json bandFitJson(const particle::TanhPairFit& fit);

// Band densities: phi_low and phi_high (slow and fast band plateau densities, {"mean", "sem"}
// over the windows), slope_low and slope_high (per unit strain, {"mean", "sem"}), change_low and
// change_high (slope x strain span), drifting_low and drifting_high, phi_mean, the plateau bin
// counts and the window_series (strain_end, phi_low, phi_high, phi_mean).
Json bandDensityJson(const particle::BandDensityResult& densities);

}  // namespace rheoband::coupling
