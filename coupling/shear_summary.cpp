#include "coupling/shear_summary.hpp"

namespace rheoband::coupling {

Json stageJson(const particle::StageResult& stage) {
  Json j;
  j["rate"] = stage.rate;
  for (const char* key : {"stress_xy", "stress_xy_virial", "pressure", "pressure_virial",
                          "energy_per_particle", "z", "z_rep", "z_att", "mu", "stress_xx",
                          "stress_yy", "granular_temperature", "inertial_number"}) {
    const auto& m = stage.means.at(key);
    j[key] = meanSem(m.mean, m.sem);
  }
  j["samples"] = stage.samples;
  j["steps"] = stage.steps;
  j["wall_seconds"] = stage.wallSeconds;
  j["ns_per_particle_step"] = stage.nsPerParticleStep;
  return j;
}

Json bandFitJson(const particle::TanhPairFit& f) {
  Json j;
  j["banded"] = f.banded;
  j["converged"] = f.converged;
  j["rate_low"] = meanSem(f.gLow, f.gLowSem);
  j["rate_high"] = meanSem(f.gHigh, f.gHighSem);
  j["centre"] = meanSem(f.centre, f.centreSem);
  j["fraction_high"] = meanSem(f.fluidFraction, f.fluidFractionSem);
  j["fraction_low"] = meanSem(f.solidFraction, f.solidFractionSem);
  j["interface_width"] = meanSem(f.interfaceWidth, f.interfaceWidthSem);
  j["chi2"] = f.chi2;
  j["dof"] = f.dof;
  return j;
}

}  // namespace rheoband::coupling
