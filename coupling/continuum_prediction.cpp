#include "coupling/continuum_prediction.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <hdf5.h>

#include "continuum/equal_area.hpp"
#include "continuum/steady.hpp"
#include "continuum/two_field.hpp"
#include "coupling/hdf5_output.hpp"

namespace rheoband::coupling {

namespace {

std::string selectionRule(continuum::KappaForm form) {
  switch (form) {
    case continuum::KappaForm::kDhont:
      return "equal areas weighted by 1/kappa(g) (gradient term kappa(g) g'')";
    case continuum::KappaForm::kDivergence:
      return "equal areas weighted by kappa(g) (gradient term (kappa(g) g')')";
    case continuum::KappaForm::kConstant: break;
  }
  return "plain equal areas (gradient term kappa g'')";
}

Json resultJson(const continuum::SteadyResult& r, double clustering) {
  Json j;
  j["rate"] = r.rate;
  j["banded"] = r.banded;
  j["selected_stress"] = r.selectedStress;
  j["rate_low"] = r.rateLow;
  j["rate_high"] = r.rateHigh;
  j["fraction_high"] = r.fractionHigh;
  j["fraction_high_lever"] = r.fractionHighLever;
  j["interface_width"] = r.interfaceWidth;
  j["slope_width"] = r.slopeWidth;
  j["interfaces"] = r.interfaces;
  j["stress_spread"] = r.stressSpread;
  j["residual"] = r.residual;
  j["message"] = r.message;
  j["warnings"] = r.warnings;
  if (r.construction) {
    j["equal_area"] = {{"stress", r.construction->stress},
                       {"rate_low", r.construction->rateLow},
                       {"rate_high", r.construction->rateHigh},
                       {"spinodal_low", r.construction->spinodalLow},
                       {"spinodal_high", r.construction->spinodalHigh}};
  } else {
    j["equal_area"] = nullptr;
  }
  j["solver"] = {{"method", "kinsol_band_reduced_4th_order"},
                 {"converged", r.converged},
                 {"newton_iterations", r.newtonIterations},
                 {"function_evaluations", r.functionEvaluations},
                 {"jacobian_evaluations", r.jacobianEvaluations},
                 {"relaxation_steps", r.relaxationSteps},
                 {"cells", r.cells},
                 {"clustering", clustering},
                 {"cells_per_width", r.cellsPerWidth},
                 {"wall_seconds", r.wallSeconds}};
  return j;
}

void writeAttribute(hid_t loc, const std::string& name, double value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(loc, name.c_str(), H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, H5T_NATIVE_DOUBLE, &value);
  H5Aclose(attr);
  H5Sclose(space);
}


ProfileRow profileOf(const continuum::SteadyResult& r) {
  return {r.rate, r.selectedStress, r.banded, r.y, r.g, {}};
}

Json spreadJson(const continuum::Spread& s) { return {{"mean", s.mean}, {"sd", s.sd}}; }

Json bootstrapJson(const continuum::SelectionBootstrap& b) {
  auto derivatives = [](const continuum::BandDerivatives& d) {
    return Json{{"dP_dphi", spreadJson(d.dPressureDPhi)},
                          {"dP_drate", spreadJson(d.dPressureDRate)},
                          {"dsigma_dphi", spreadJson(d.dStressDPhi)}};
  };
  return {{"samples", b.samples},
          {"banded", b.banded},
          {"selected_stress", spreadJson(b.stress)},
          {"selected_pressure", spreadJson(b.pressure)},
          {"phi_low", spreadJson(b.phiLow)},
          {"phi_high", spreadJson(b.phiHigh)},
          {"fraction_high", spreadJson(b.fractionHigh)},
          {"density_contrast", spreadJson(b.densityContrast)},
          {"slow_band", derivatives(b.slow)},
          {"fast_band", derivatives(b.fast)},
          {"stress_shift", spreadJson(b.stressShift)},
          {"fraction_shift", spreadJson(b.fractionShift)}};
}

Json bandStateJson(const continuum::BandState& b) {
  return {{"rate", b.rate},
          {"phi", b.phi},
          {"stress", b.stress.value},
          {"pressure", b.pressure.value},
          {"dP_dphi", b.pressure.dPhi},
          {"dP_drate", b.pressure.dRate},
          {"dsigma_dphi", b.stress.dPhi},
          {"dsigma_drate", b.stress.dRate}};
}

Json selectionJson(const continuum::TwoFieldSelection& s) {
  return {{"banded", s.banded},
          {"admissible", s.admissible},
          {"selected_stress", s.stress},
          {"selected_pressure", s.pressure},
          {"rate_low", s.rateLow},
          {"rate_high", s.rateHigh},
          {"phi_low", s.phiLow},
          {"phi_high", s.phiHigh},
          {"fraction_high", s.fractionHigh},
          {"slow_band", bandStateJson(s.slow)},
          {"fast_band", bandStateJson(s.fast)},
          {"message", s.message}};
}

Json twoFieldJson(const continuum::TwoFieldResult& r) {
  Json j;
  j["rate"] = r.rate;
  const auto& sel = *r.construction;
  j["banded"] = r.banded;
  if (!sel.admissible) {
    // No admissible state: no numbers, the reason instead.
    for (const char* k : {"selected_stress", "selected_pressure", "rate_low", "rate_high",
                          "phi_low", "phi_high", "fraction_high", "interface_width"}) {
      j[k] = nullptr;
    }
    j["inadmissible"] = sel.inadmissible;
  } else {
    j["selected_stress"] = r.selectedStress;
    j["selected_pressure"] = r.selectedPressure;
    j["rate_low"] = r.rateLow;
    j["rate_high"] = r.rateHigh;
    j["phi_low"] = r.phiLow;
    j["phi_high"] = r.phiHigh;
    j["fraction_high"] = r.fractionHigh;
    j["interface_width"] = r.interfaceWidth;
    j["inadmissible"] = nullptr;
  }
  j["interfaces"] = r.interfaces;
  j["stress_spread"] = r.stressSpread;
  j["pressure_spread"] = r.pressureSpread;
  j["residual"] = r.residual;
  j["message"] = r.message;
  std::vector<std::string> warnings = r.warnings;
  warnings.insert(warnings.end(), sel.warnings.begin(), sel.warnings.end());
  j["warnings"] = warnings;
  j["constant_pressure_selection"] = selectionJson(sel);
  j["solver"] = {{"method", "kinsol_band_two_field_reduced_4th_order"},
                 {"converged", r.converged},
                 {"newton_iterations", r.newtonIterations},
                 {"function_evaluations", r.functionEvaluations},
                 {"cells", r.cells},
                 {"cells_per_width", r.cellsPerWidth},
                 {"wall_seconds", r.wallSeconds}};
  return j;
}

// The one-field (constant-volume) answer of the local construction: stress and fluid fraction.
std::pair<double, double> oneFieldConstruction(const continuum::FlowCurve& curve, double rate) {
  const auto pair = continuum::equalAreaPair(curve, continuum::Gradient{}, rate);
  if (pair && rate > pair->rateLow && rate < pair->rateHigh) {
    return {pair->stress, (rate - pair->rateLow) / (pair->rateHigh - pair->rateLow)};
  }
  return {curve.stress(rate), pair && rate >= pair->rateHigh ? 1.0 : 0.0};
}

struct ModelChoice {
  bool twoField = false;
  std::string reason;
};

// Auto: the one-field model where the density coupling changes neither the stress, nor the
// fraction, nor the band densities beyond twice their bootstrap spread.
ModelChoice chooseModel(const continuum::TwoFieldSelection& sel, double stress1, double fraction1,
                        const continuum::SelectionBootstrap& boot) {
  if (!sel.admissible) return {true, "no admissible state: " + sel.inadmissible};
  const double dStress = sel.stress - stress1, dFraction = sel.fractionHigh - fraction1;
  const double contrast = sel.phiLow - sel.phiHigh;
  const double sdStress = boot.stressShift.sd, sdFraction = boot.fractionShift.sd;
  const double sdContrast = boot.densityContrast.sd;
  const std::string numbers = fmt::format(
      "the density coupling shifts the stress by {:.4g} (2 sd {:.3g}), the fluid fraction by "
      "{:.4g} (2 sd {:.3g}) and separates the band densities by {:.4g} (2 sd {:.3g}; {} bootstrap "
      "samples)",
      dStress, 2.0 * sdStress, dFraction, 2.0 * sdFraction, contrast, 2.0 * sdContrast,
      boot.samples);
  const bool within = std::abs(dStress) <= 2.0 * sdStress &&
                      std::abs(dFraction) <= 2.0 * sdFraction &&
                      std::abs(contrast) <= 2.0 * sdContrast;
  if (within) return {false, "one-field (constant volume) model: " + numbers + ", within the uncertainty"};
  return {true, "two-field model: " + numbers + ", beyond the uncertainty"};
}

}  // namespace

// profile.h5: /rate, /selected_stress, /banded (one entry per rate) and /profiles/NNN/{y, g}
// (and phi with the two-field model) with attributes rate, selected_stress, banded.
void writePredictionProfiles(const std::string& path, const std::vector<ProfileRow>& rows) {
  Hdf5File file(path);  // built in memory; written, synced and renamed when closed
  std::vector<double> rate, stress, banded;
  for (const auto& r : rows) {
    rate.push_back(r.rate);
    stress.push_back(r.stress);
    banded.push_back(r.banded ? 1.0 : 0.0);
  }
  writeDataset(file.id(), "rate", rate);
  writeDataset(file.id(), "selected_stress", stress);
  writeDataset(file.id(), "banded", banded);
  file.group("profiles");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const hid_t g = file.group(fmt::format("profiles/{:03d}", i));
    writeDataset(g, "y", rows[i].y);
    writeDataset(g, "g", rows[i].g);
    if (!rows[i].phi.empty()) writeDataset(g, "phi", rows[i].phi);
    writeAttribute(g, "rate", rows[i].rate);
    writeAttribute(g, "selected_stress", rows[i].stress);
    writeAttribute(g, "banded", rows[i].banded ? 1.0 : 0.0);
  }
}

ContinuumPrediction predictContinuum(const ContinuumScene& cs) {
  ContinuumPrediction out;
  auto& profiles = out.profiles;
  auto& lines = out.lines;
  Json list = Json::array();
  double wall = 0.0;
  auto warn = [](double rate, const std::vector<std::string>& warnings) {
    for (const auto& w : warnings) std::fprintf(stderr, "rheoband: warning: rate %g: %s\n", rate, w.c_str());
  };
  std::vector<continuum::SteadyResult> oneField;
  if (cs.model != ContinuumModel::kTwoField) {
    oneField = continuum::solveSteadySweep(cs.problem, cs.rates, cs.options);
  }
  for (std::size_t i = 0; i < cs.rates.size(); ++i) {
    const double rate = cs.rates[i];
    if (!cs.surface) {
      const auto& r = oneField[i];
      auto j = resultJson(r, cs.options.clustering);
      j["selected_pressure"] = nullptr;
      j["phi_low"] = nullptr;
      j["phi_high"] = nullptr;
      j["inadmissible"] = nullptr;
      j["model"] = "one_field";
      j["model_reason"] = "the flow curve (" + cs.problem.curve->name() +
                          ") has no density dependence: one field";
      list.push_back(j);
      profiles.push_back(profileOf(r));
      wall += r.wallSeconds;
      warn(rate, r.warnings);
      lines.push_back(fmt::format("rate {:<10.6g} {}  stress {:<14.10g} low {:<10.6g} high {:<10.6g} "
                                  "fraction_high {:<8.4g} width {:<10.4g} {}",
                                  r.rate, r.banded ? "banded     " : "homogeneous", r.selectedStress,
                                  r.rateLow, r.rateHigh, r.fractionHigh, r.interfaceWidth,
                                  r.banded ? "" : r.message));
      continue;
    }
    continuum::TwoFieldProblem tp;
    tp.surface = cs.surface;
    tp.kappa = cs.problem.gradient.kappa0;
    tp.kappaPhi = cs.kappaPhi;
    tp.height = cs.problem.height;
    tp.rate = rate;
    tp.phiMean = cs.phiMean;
    std::optional<continuum::TwoFieldResult> two;
    std::optional<continuum::SelectionBootstrap> boot;
    ModelChoice choice;
    if (cs.model != ContinuumModel::kOneField) {
      continuum::TwoFieldOptions to;
      to.cells = cs.options.cells;
      to.cellsPerWidth = cs.options.cellsPerWidth;
      to.bandPairs = cs.options.bandPairs;
      to.tolerance = std::max(cs.options.tolerance, 1e-11);
      two = continuum::solveTwoField(tp, to);
      boot = continuum::bootstrapSelection(cs.surface->grid(), rate, cs.phiMean,
                                           cs.bootstrapSamples, cs.bootstrapSeed,
                                           two->construction->pressure);
      wall += two->wallSeconds;
    }
    if (cs.model == ContinuumModel::kOneField) {
      choice = {false, "forced by continuum.model = \"one_field\" (constant-volume curve at phi = " +
                           fmt::format("{:.6g}", cs.phiMean) + ")"};
    } else if (cs.model == ContinuumModel::kTwoField) {
      choice = {true, "forced by continuum.model = \"two_field\""};
    } else {
      const auto [stress1, fraction1] = oneFieldConstruction(*cs.problem.curve, rate);
      choice = chooseModel(*two->construction, stress1, fraction1, *boot);
    }
    Json j;
    if (choice.twoField) {
      j = twoFieldJson(*two);
      warn(rate, j["warnings"].get<std::vector<std::string>>());
      profiles.push_back({two->rate, two->selectedStress, two->banded, two->y, two->g, two->phi});
      const auto& sel = *two->construction;
      lines.push_back(
          !sel.admissible
              ? fmt::format("rate {:<10.6g} inadmissible  {}", rate, sel.inadmissible)
              : fmt::format("rate {:<10.6g} {}  stress {:<14.10g} pressure {:<12.6g} phi_low "
                            "{:<9.5g} phi_high {:<9.5g} fraction_high {:<8.4g} two_field {}",
                            rate, two->banded ? "banded     " : "homogeneous", two->selectedStress,
                            two->selectedPressure, two->phiLow, two->phiHigh, two->fractionHigh,
                            two->banded ? "" : two->message));
    } else {
      const auto& r = oneField[i];
      j = resultJson(r, cs.options.clustering);
      const auto low = cs.surface->pressure(r.rateLow, cs.phiMean).value;
      const auto high = cs.surface->pressure(r.rateHigh, cs.phiMean).value;
      // One field at constant volume: the bands' pressures differ; there is no balanced one.
      j["selected_pressure"] = r.banded ? Json(nullptr) : Json(low);
      j["pressure_imbalance"] = high - low;
      j["phi_low"] = cs.phiMean;
      j["phi_high"] = cs.phiMean;
      j["inadmissible"] = nullptr;
      if (two) j["constant_pressure_selection"] = selectionJson(*two->construction);
      profiles.push_back(profileOf(r));
      wall += r.wallSeconds;
      warn(rate, r.warnings);
      lines.push_back(fmt::format("rate {:<10.6g} {}  stress {:<14.10g} low {:<10.6g} high {:<10.6g} "
                                  "fraction_high {:<8.4g} one_field {}",
                                  r.rate, r.banded ? "banded     " : "homogeneous", r.selectedStress,
                                  r.rateLow, r.rateHigh, r.fractionHigh, r.banded ? "" : r.message));
    }
    j["model"] = choice.twoField ? "two_field" : "one_field";
    j["model_reason"] = choice.reason;
    if (boot) j["bootstrap"] = bootstrapJson(*boot);
    list.push_back(j);
  }
  Json summary;
  summary["command"] = "predict";
  auto curve = continuumCurveJson(*cs.problem.curve);
  curve["source"] = cs.curveSource;
  if (cs.surface) {
    const auto [p0, p1] = cs.surface->phiRange();
    const auto [r0, r1] = cs.surface->rateRange();
    curve["model"] = "surface";
    curve["phi_range"] = {p0, p1};
    curve["rate_range"] = {r0, r1};
    curve["regularization"] = cs.surface->regularization();
  }
  summary["flow_curve"] = curve;
  summary["gradient"] = {{"kappa", cs.problem.gradient.kappa0},
                         {"form", continuum::kappaFormName(cs.problem.gradient.form)},
                         {"kappa_slope", cs.problem.gradient.kappaSlope},
                         {"selection_rule", selectionRule(cs.problem.gradient.form)}};
  if (cs.surface) {
    summary["phi"] = cs.phiMean;
    summary["kappa_phi"] = cs.kappaPhi;
    summary["bootstrap_samples"] = cs.bootstrapSamples;
  }
  summary["model"] = continuumModelName(cs.model);
  summary["height"] = cs.problem.height;
  summary["band_pairs"] = cs.options.bandPairs;
  summary["predictions"] = list;
  summary["wall_seconds"] = wall;
  out.summary = std::move(summary);
  return out;
}

}  // namespace rheoband::coupling
