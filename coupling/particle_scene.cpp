#include "coupling/particle_scene.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace rheoband::coupling {

ParticleScene readParticleScene(const Scene& scene, bool ratesAllowed) {
  ParticleScene ps;
  auto& sys = ps.system;
  sys.n = scene.integer("system.n", 1000, closed(2, 2e8));
  sys.phi = scene.real("system.phi", 0.75, halfOpen(0.0, 1.2));
  sys.u = scene.real("system.u", 0.0, closed(0.0, 0.5));
  sys.damping = scene.real("system.damping", 2.0, atLeast(0.0));
  sys.sizeRatio = scene.real("system.size_ratio", 1.4, closed(1.0, 10.0));
  sys.seed = static_cast<std::uint64_t>(scene.integer("system.seed", 1, closed(0, 9e15)));
  sys.relaxSteps = scene.integer("system.relax_steps", 1000, closed(0, 1e9));
  auto& in = ps.integrator;
  in.dt = scene.real("integrator.dt", 0.02, above(0.0));
  const double limit = particle::timeStepLimit(sys);
  if (in.dt > limit || in.dt < 1e-6) {
    throw std::invalid_argument(fmt::format(
        "scene key integrator.dt = {} is outside the allowed range [1e-06, {:.4g}] (above: the "
        "stability limit of the contact stiffness with damping b = {}; below: steps too small "
        "to advance the state)",
        in.dt, limit, sys.damping));
  }
  in.skin = scene.real("integrator.skin", 0.3, halfOpen(0.0, 5.0));
  in.threads = static_cast<int>(scene.integer("integrator.threads", 0, closed(0, 1024)));
  if (scene.has("shear.rates")) {
    if (!ratesAllowed) {
      throw std::invalid_argument(
          "scene key shear.rates is a list for `flowcurve`; this command takes one shear.rate");
    }
    if (scene.has("shear.rate")) {
      throw std::invalid_argument("scene keys shear.rate and shear.rates are exclusive: give one");
    }
    ps.rates = scene.realList("shear.rates", above(0.0));
  } else {
    ps.rates = {scene.real("shear.rate", 1e-3, above(0.0))};
  }
  ps.transientStrain = scene.real("shear.transient_strain", 2.0, atLeast(0.0));
  ps.measureStrain = scene.real("shear.measure_strain", 6.0, above(0.0));
  ps.sampleEvery = scene.integer("shear.sample_every", 0, closed(0, 1e12));
  ps.blocks = static_cast<int>(scene.integer("shear.blocks", 10, closed(2, 1000)));
  ps.checkpointEverySteps = scene.integer("output.checkpoint_every", 0, closed(0, 1e15));
  ps.checkpointSeconds = scene.real("output.checkpoint_seconds", 60.0, above(0.0));
  ps.progress = scene.boolean("output.progress", true);
  particle::validate(sys, in);
  return ps;
}

particle::ShearRunOptions shearOptions(const ParticleScene& ps, double rate) {
  particle::ShearRunOptions o;
  o.stages = {{rate, ps.transientStrain, ps.measureStrain}};
  o.sampleEvery = ps.sampleEvery;
  o.blocks = ps.blocks;
  o.checkpointEverySteps = ps.checkpointEverySteps;
  o.checkpointSeconds = ps.checkpointSeconds;
  o.progress = ps.progress;
  return o;
}

}  // namespace rheoband::coupling
