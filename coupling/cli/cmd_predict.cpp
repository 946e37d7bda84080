// rheoband predict SCENE: the continuum prediction (selected stress, band rates and fractions,
// interface width, profile) at each rate of continuum.rate / continuum.rates.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <hdf5.h>

#include "continuum/steady.hpp"
#include "coupling/cli/common.hpp"
#include "coupling/hdf5_output.hpp"
#include "coupling/continuum_scene.hpp"
#include "coupling/summary.hpp"

namespace rheoband::cli {

namespace {

using coupling::writeDataset;

// The cubic of the research note at three fluid fractions; runs in milliseconds.
constexpr const char* kDefaultPredictScene = R"(# rheoband default continuum prediction
[continuum]
height = 10.0
rates = [1.6, 2.0, 2.4]
kappa = 1e-2

[continuum.flow_curve]
model = "cubic"
sigma_star = 1.0
a = 1.0
delta = 1.0
g_m = 2.0
)";

struct PredictCommand {
  CommonOptions common;
};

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

coupling::Json resultJson(const continuum::SteadyResult& r, double clustering) {
  coupling::Json j;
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

// profile.h5: /rate, /selected_stress, /banded (one entry per rate) and /profiles/NNN/{y, g}
// with attributes rate, selected_stress, banded.
void writeProfiles(const std::string& path, const std::vector<continuum::SteadyResult>& results) {
  const std::string tmp = path + ".tmp";
  const hid_t file = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (file < 0) throw std::runtime_error("cannot create " + tmp);
  std::vector<double> rate, stress, banded;
  for (const auto& r : results) {
    rate.push_back(r.rate);
    stress.push_back(r.selectedStress);
    banded.push_back(r.banded ? 1.0 : 0.0);
  }
  writeDataset(file, "rate", rate);
  writeDataset(file, "selected_stress", stress);
  writeDataset(file, "banded", banded);
  const hid_t group = H5Gcreate2(file, "profiles", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  for (std::size_t i = 0; i < results.size(); ++i) {
    const hid_t g = H5Gcreate2(group, fmt::format("{:03d}", i).c_str(), H5P_DEFAULT, H5P_DEFAULT,
                               H5P_DEFAULT);
    writeDataset(g, "y", results[i].y);
    writeDataset(g, "g", results[i].g);
    writeAttribute(g, "rate", results[i].rate);
    writeAttribute(g, "selected_stress", results[i].selectedStress);
    writeAttribute(g, "banded", results[i].banded ? 1.0 : 0.0);
    H5Gclose(g);
  }
  H5Gclose(group);
  H5Fclose(file);
  std::filesystem::rename(tmp, path);
}

void runPredict(const PredictCommand& cmd) {
  const coupling::Scene scene = loadScene(cmd.common, kDefaultPredictScene);
  const coupling::ContinuumScene cs = coupling::readContinuumScene(scene);
  const auto results = continuum::solveSteadySweep(cs.problem, cs.rates, cs.options);
  const std::filesystem::path out(cmd.common.out);
  std::filesystem::create_directories(out);
  writeProfiles((out / "profile.h5").string(), results);

  coupling::Json summary;
  summary["command"] = "predict";
  auto curve = coupling::continuumCurveJson(*cs.problem.curve);
  curve["source"] = cs.curveSource;
  summary["flow_curve"] = curve;
  summary["gradient"] = {{"kappa", cs.problem.gradient.kappa0},
                         {"form", continuum::kappaFormName(cs.problem.gradient.form)},
                         {"kappa_slope", cs.problem.gradient.kappaSlope},
                         {"selection_rule", selectionRule(cs.problem.gradient.form)}};
  summary["height"] = cs.problem.height;
  summary["band_pairs"] = cs.options.bandPairs;
  coupling::Json list = coupling::Json::array();
  double wall = 0.0;
  for (const auto& r : results) {
    list.push_back(resultJson(r, cs.options.clustering));
    wall += r.wallSeconds;
    for (const auto& w : r.warnings) std::fprintf(stderr, "rheoband: warning: rate %g: %s\n", r.rate, w.c_str());
  }
  summary["predictions"] = list;
  summary["wall_seconds"] = wall;
  summary["profile_file"] = (out / "profile.h5").string();
  summary["scene"] = scene.toToml();
  coupling::writeJsonFile(out.string(), summary);
  for (const auto& r : results) {
    std::printf("rate %-10.6g %s  stress %-14.10g low %-10.6g high %-10.6g fraction_high %-8.4g "
                "width %-10.4g %s\n",
                r.rate, r.banded ? "banded    " : "homogeneous", r.selectedStress, r.rateLow,
                r.rateHigh, r.fractionHigh, r.interfaceWidth, r.banded ? "" : r.message.c_str());
  }
}

}  // namespace

void registerPredict(CLI::App& app) {
  auto cmd = std::make_shared<PredictCommand>();
  auto* sub = app.add_subcommand(
      "predict", "continuum prediction: selected stress, band rates, fractions, interface width, profile");
  addCommonOptions(*sub, cmd->common, false);
  sub->callback([cmd] { runPredict(*cmd); });
}

}  // namespace rheoband::cli
