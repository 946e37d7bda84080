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
      "shear.rate", "shear.rates", "shear.transient_strain", "shear.measure_strain",
      "shear.sample_every", "shear.blocks",
      // output and restart
      "output.checkpoint_every", "output.checkpoint_seconds", "output.progress",
      // continuum solver (continuum/)
      "continuum.height", "continuum.rate", "continuum.rates", "continuum.kappa",
      "continuum.cells", "continuum.flow_curve.*", "continuum.*",
      // coupling steps
      "fit.*", "predict.*", "band.*", "compare.*", "pipeline.*", "observables.*", "ramp.*",
  };
  return keys;
}

}  // namespace rheoband::coupling
