// The registry of scene keys. Each reader of a scene section adds its keys here, so that a typo
// in any scene is an error whatever command reads it. Documented in docs/scenes.md.
#include "coupling/scene.hpp"

namespace rheoband::coupling {

const std::set<std::string>& knownSceneKeys() {
  static const std::set<std::string> keys = {
      // particle system (particle/system_params.hpp)
      "system.n", "system.phi", "system.u", "system.damping", "system.size_ratio", "system.seed",
      "system.relax_steps",
      // integrator and neighbour list
      "integrator.dt", "integrator.skin", "integrator.threads",
      // steady shear protocol
      "shear.rate", "shear.rates", "shear.rate_min", "shear.rate_max", "shear.rate_count", "shear.transient_strain", "shear.measure_strain",
      "shear.sample_every", "shear.blocks",
      // output and restart
      "output.checkpoint_every", "output.checkpoint_seconds", "output.progress",
      // continuum solver (continuum/)
      "continuum.height", "continuum.rate", "continuum.rates", "continuum.kappa",
      "continuum.kappa_form", "continuum.kappa_slope", "continuum.cells",
      "continuum.cells_per_width", "continuum.band_pairs", "continuum.tolerance",
      "continuum.clustering", "continuum.cluster_width",
      "continuum.flow_curve.model", "continuum.flow_curve.file",
      "continuum.phi", "continuum.kappa_phi", "continuum.model", "continuum.bootstrap_samples",
      "continuum.bootstrap_seed",
      // flow-curve parameters (continuum/flow_curve.hpp, flowCurveModels())
      "continuum.flow_curve.sigma_star", "continuum.flow_curve.a", "continuum.flow_curve.delta",
      "continuum.flow_curve.g_m", "continuum.flow_curve.eta", "continuum.flow_curve.A",
      "continuum.flow_curve.g0", "continuum.flow_curve.sigma_y", "continuum.flow_curve.k",
      "continuum.flow_curve.n", "continuum.flow_curve.regularization",
      "continuum.flow_curve.overshoot", "continuum.flow_curve.g_c", "continuum.flow_curve.B",
      "continuum.flow_curve.sigma_a", "continuum.flow_curve.tau_a", "continuum.flow_curve.m",
      // coupling steps
      "flowcurve.parallel", "flowcurve.seeds", "surface.phis", "fit.*", "predict.draws", "predict.seed", "band.n", "band.rates", "band.transient_strain", "band.measure_strain", "band.bins",
      "band.window_strain", "band.cavity_every", "band.cavity_probe", "band.parallel", "band.seeds", "ramp.rates", "ramp.strain_per_rate", "observables.structure_factor", "observables.non_affine",
      "observables.every", "observables.q_max",
  };
  return keys;
}

}  // namespace rheoband::coupling
