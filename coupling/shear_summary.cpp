#include "coupling/shear_summary.hpp"

#include <cmath>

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

Json steadyJson(const SteadyWindow& window) {
  Json j = stageJson(window.stage);
  j["steady_start_strain"] = window.startStrain;
  j["drift_sigma"] = window.judgement.driftSigma;
  j["stationary"] = window.judgement.stationary;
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

Json bandDensityJson(const particle::BandDensityResult& d) {
  auto finite = [](double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); };
  Json j;
  j["phi_low"] = meanSem(d.low.mean, d.low.sem);
  j["phi_high"] = meanSem(d.high.mean, d.high.sem);
  j["phi_mean"] = finite(d.phiMean);
  j["slope_low"] = meanSem(d.low.slope, d.low.slopeSem);
  j["slope_high"] = meanSem(d.high.slope, d.high.slopeSem);
  j["change_low"] = finite(d.low.change);
  j["change_high"] = finite(d.high.change);
  j["drifting_low"] = d.low.drifting;
  j["drifting_high"] = d.high.drifting;
  j["plateau_bins_low"] = d.lowBins.size();
  j["plateau_bins_high"] = d.highBins.size();
  if (d.hasNormalStress) {
    j["normal_stress_low"] = meanSem(d.normalLow.mean, d.normalLow.sem);
    j["normal_stress_high"] = meanSem(d.normalHigh.mean, d.normalHigh.sem);
  }
  if (d.hasCavities) {
    j["cavity_low"] = meanSem(d.cavityLow.mean, d.cavityLow.sem);
    j["cavity_high"] = meanSem(d.cavityHigh.mean, d.cavityHigh.sem);
    j["phi_material_low"] = meanSem(d.materialLow.mean, d.materialLow.sem);
    j["phi_material_high"] = meanSem(d.materialHigh.mean, d.materialHigh.sem);
    j["slope_cavity_high"] = meanSem(d.cavityHigh.slope, d.cavityHigh.slopeSem);
    j["drifting_cavity_high"] = d.cavityHigh.drifting;
  }
  Json series = Json::array();
  for (const auto& w : d.windows) {
    Json entry = {{"strain_end", w.strainEnd}, {"phi_low", finite(w.phiLow)},
                  {"phi_high", finite(w.phiHigh)}, {"phi_mean", finite(w.phiMean)}};
    if (d.hasNormalStress) {
      entry["normal_stress_low"] = finite(w.normalLow);
      entry["normal_stress_high"] = finite(w.normalHigh);
    }
    if (d.hasCavities) {
      entry["cavity_low"] = finite(w.cavityLow);
      entry["cavity_high"] = finite(w.cavityHigh);
    }
    series.push_back(entry);
  }
  j["window_series"] = series;
  return j;
}

}  // namespace rheoband::coupling
