#pragma once
// summary.json fragments for particle runs (the keys of the design's contract).
#include "coupling/summary.hpp"
#include "particle/observables/band_analysis.hpp"
#include "particle/shear_run.hpp"

namespace rheoband::coupling {

// stress_xy, stress_xy_virial, pressure, energy_per_particle, z, z_rep, z_att, mu, ... each as
// {"mean", "sem"}, plus steps, wall_seconds, ns_per_particle_step.
Json stageJson(const particle::StageResult& stage);

// A tanh-pair band fit: banded, converged, rate_low, rate_high, fraction_high (fluid) and
// fraction_low (solid), interface_width, centre (each {"mean", "sem"}), chi2, dof.
Json bandFitJson(const particle::TanhPairFit& fit);

}  // namespace rheoband::coupling
