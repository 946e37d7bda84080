#include "coupling/continuum_scene.hpp"
#include "coupling/surface_data.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "continuum/two_field.hpp"
#include "coupling/fit.hpp"

namespace rheoband::coupling {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A coupling fit seen through the continuum interface. A fitted form with a finite stress at
// g -> 0 (a yield stress: the attractive forms) is regularized as the analytic Herschel-Bulkley
// curve is, by the factor (1 - exp(-g / eps)) (Papanastasiou), so that a solid band is a band at
// g ~ 0 rather than a jump of the curve. eps = 1e-2 x the lowest fitted rate, reported as the
// parameter `regularization`; the fit is untouched for g >> eps.
class FitFlowCurve final : public continuum::FlowCurve {
 public:
  explicit FitFlowCurve(std::unique_ptr<FittedCurve> fit) : fit_(std::move(fit)) {
    const auto [lo, hi] = fit_->rateRange();
    regularization_ = (lo > 0.0 && std::isfinite(lo)) ? 1e-2 * lo : 1e-9;
    scale_ = (lo > 0.0 && std::isfinite(hi)) ? std::sqrt(lo * hi) : 1.0;
  }
  double stress(double g) const override {
    return fit_->stress(g) * (1.0 - std::exp(-std::abs(g) / regularization_));
  }
  double slope(double g) const override {
    const double e = std::exp(-std::abs(g) / regularization_);
    // at g = 0 the factor (1 - e) vanishes where a fitted power g^n (n < 1) has infinite slope
    const double fitted = e < 1.0 ? fit_->slope(g) * (1.0 - e) : 0.0;
    return fitted + std::abs(fit_->stress(g)) * e / regularization_;
  }
  std::string name() const override { return fit_->model(); }
  double rateScale() const override { return scale_; }
  std::map<std::string, double> parameters() const override {
    std::map<std::string, double> p;
    const auto names = fit_->parameterNames();
    for (std::size_t k = 0; k < names.size(); ++k) {
      p[names[k]] = fit_->parameters()(static_cast<Eigen::Index>(k));
    }
    p["regularization"] = regularization_;
    return p;
  }

 private:
  std::unique_ptr<FittedCurve> fit_;
  double regularization_ = 1e-9;
  double scale_ = 1.0;
};

bool isFitModel(const std::string& model) {
  for (const auto& name : flowModelNames()) {
    if (name == model) return true;
  }
  return false;
}

}  // namespace

std::shared_ptr<const continuum::FlowCurve> asContinuumCurve(std::unique_ptr<FittedCurve> fit) {
  return std::make_shared<FitFlowCurve>(std::move(fit));
}

std::shared_ptr<const continuum::FlowCurve> loadFlowCurveFile(const std::string& path) {
  namespace fs = std::filesystem;
  const std::string file =
      fs::is_directory(path) ? (fs::path(path) / "flow_curve.json").string() : path;
  const Json j = readJsonFile(file);
  if (!j.is_object() || !j.contains("model") || !j["model"].is_string()) {
    throw std::invalid_argument(fmt::format("flow-curve file '{}' has no string 'model'", file));
  }
  const std::string model = j["model"].get<std::string>();
  std::shared_ptr<const continuum::FlowCurve> curve;
  bool yieldStress = false;
  if (isFitModel(model)) {
    auto fit = loadFittedCurve(file);
    const double lowest = fit->rateRange().first;
    yieldStress = lowest > 0.0 && fit->stress(1e-3 * lowest) > 0.5 * fit->stress(lowest);
    curve = std::make_shared<FitFlowCurve>(std::move(fit));
  } else {
    if (!j.contains("parameters") || !j["parameters"].is_object()) {
      throw std::invalid_argument(fmt::format("flow-curve file '{}' has no object 'parameters'", file));
    }
    std::map<std::string, double> p;
    for (const auto& [k, v] : j["parameters"].items()) {
      if (!v.is_number()) {
        throw std::invalid_argument(
            fmt::format("flow-curve file '{}': parameters.{} = {} is not a number", file, k, v.dump()));
      }
      p[k] = v.get<double>();
    }
    curve = continuum::makeFlowCurve(model, p, fmt::format("flow-curve file '{}': parameters", file));
  }
  if (j.contains("rate_range")) {
    const Json& r = j["rate_range"];
    if (!r.is_array() || r.size() != 2 || !r[0].is_number() || !r[1].is_number() ||
        !(r[0].get<double>() < r[1].get<double>())) {
      throw std::invalid_argument(
          fmt::format("flow-curve file '{}': rate_range = {} must be [low, high] with low < high",
                      file, r.dump()));
    }
    double low = r[0].get<double>();
    // A yield stress (finite stress as g -> 0) makes the slow band a solid band at g ~ 0, below
    // any measured rate by nature: the regularized curve is admitted down to 0 then.
    if (yieldStress) low = 0.0;
    curve = std::make_shared<continuum::RangedCurve>(curve, low, r[1].get<double>());
  }
  return curve;
}


continuum::SurfaceGrid continuumSurfaceGrid(const Surface& surface, const std::string& origin) {
  continuum::SurfaceGrid g{surface.phi,      surface.rate,        surface.stressXy,
                           surface.pressure, surface.stressXySem, surface.pressureSem};
  continuum::validateSurfaceGrid(g, origin);
  return g;
}

continuum::SurfaceGrid loadSurfaceFile(const std::string& path) {
  // the file format is read once, by readSurfaceFile (coupling/surface_data.hpp)
  return continuumSurfaceGrid(readSurfaceFile(path), fmt::format("surface file '{}'", path));
}

void readSurfaceModelKeys(const Scene& scene, ContinuumScene& cs) {
  const std::string modelKey = scene.string("continuum.model", "auto", {"auto", "one_field", "two_field"});
  cs.model = modelKey == "one_field"   ? ContinuumModel::kOneField
             : modelKey == "two_field" ? ContinuumModel::kTwoField
                                       : ContinuumModel::kAuto;
  cs.kappaPhi = scene.real("continuum.kappa_phi", 0.0, atLeast(0.0));
  cs.bootstrapSamples =
      static_cast<int>(scene.integer("continuum.bootstrap_samples", 32, closed(0, 10000)));
  cs.bootstrapSeed =
      static_cast<std::uint64_t>(scene.integer("continuum.bootstrap_seed", 1, closed(0, 1e15)));
}

std::string continuumModelName(ContinuumModel model) {
  switch (model) {
    case ContinuumModel::kOneField: return "one_field";
    case ContinuumModel::kTwoField: return "two_field";
    case ContinuumModel::kAuto: break;
  }
  return "auto";
}

ContinuumScene readContinuumScene(const Scene& scene) {
  ContinuumScene cs;
  auto& p = cs.problem;
  p.height = scene.real("continuum.height", above(0.0));
  p.gradient.kappa0 = scene.real("continuum.kappa", above(0.0));
  p.gradient.form = continuum::kappaFormFromName(scene.string(
      "continuum.kappa_form", "constant", {"constant", "dhont", "divergence"}));
  p.gradient.kappaSlope = scene.real("continuum.kappa_slope", 0.0, Range{-kInf, kInf});
  if (scene.has("continuum.rates") && scene.has("continuum.rate")) {
    throw std::invalid_argument(
        "scene keys continuum.rate and continuum.rates are both set: give one of them");
  }
  if (scene.has("continuum.rates")) {
    cs.rates = scene.realList("continuum.rates", Range{-kInf, kInf});
  } else {
    cs.rates = {scene.real("continuum.rate", Range{-kInf, kInf})};
  }
  cs.options.cells = static_cast<int>(scene.integer("continuum.cells", 0, closed(0, 1e8)));
  if (cs.options.cells != 0 && cs.options.cells < 16) {
    throw std::invalid_argument(fmt::format(
        "scene key continuum.cells = {} is outside the allowed range: 0 (automatic) or [16, 1e8]",
        cs.options.cells));
  }
  cs.options.cellsPerWidth = scene.real("continuum.cells_per_width", 12.0, closed(2.0, 1e4));
  cs.options.bandPairs = static_cast<int>(scene.integer("continuum.band_pairs", 1, closed(1, 1000)));
  cs.options.tolerance = scene.real("continuum.tolerance", 1e-12, closed(1e-16, 1e-2));
  cs.options.clustering = scene.real("continuum.clustering", 0.0, closed(0.0, 1e4));
  cs.options.clusterWidth = scene.real("continuum.cluster_width", 4.0, closed(0.1, 1e3));

  const bool hasFile = scene.has("continuum.flow_curve.file");
  const bool hasModel = scene.has("continuum.flow_curve.model");
  const bool surfaceModel =
      hasModel && scene.string("continuum.flow_curve.model", "") == "surface";
  // A relative path is relative to the scene file.
  auto scenePath = [&](const std::string& file) {
    std::filesystem::path path(file);
    if (path.is_relative() && scene.origin() != "scene" &&
        std::filesystem::exists(std::filesystem::path(scene.origin()).parent_path() / path)) {
      path = std::filesystem::path(scene.origin()).parent_path() / path;
    }
    return path.string();
  };
  readSurfaceModelKeys(scene, cs);
  if (surfaceModel) {
    if (!hasFile) {
      throw std::invalid_argument(
          "scene table continuum.flow_curve: model = \"surface\" needs file = PATH (a surface.json)");
    }
    const auto* table = scene.table().at_path("continuum.flow_curve").as_table();
    if (table != nullptr && table->size() > 2) {
      throw std::invalid_argument("scene table continuum.flow_curve: model = \"surface\" takes only "
                                  "file; the data come from the file");
    }
    const std::string path = scenePath(scene.string("continuum.flow_curve.file", ""));
    cs.surface = std::make_shared<const continuum::FlowSurface>(loadSurfaceFile(path));
    cs.curveSource = path;
    if (!scene.has("continuum.phi")) {
      throw std::invalid_argument("scene key continuum.phi (the mean volume fraction) is required "
                                  "with continuum.flow_curve.model = \"surface\"");
    }
    const auto [phiLo, phiHi] = cs.surface->phiRange();
    cs.phiMean = scene.real("continuum.phi", closed(phiLo, phiHi));
    p.curve = std::make_shared<continuum::ConstantVolumeCurve>(cs.surface, cs.phiMean);
    if (cs.model != ContinuumModel::kOneField && p.gradient.form != continuum::KappaForm::kConstant) {
      throw std::invalid_argument(fmt::format(
          "scene key continuum.kappa_form = \"{}\" is not allowed with the two-field model: it "
          "uses constant kappa (set continuum.model = \"one_field\" or kappa_form = \"constant\")",
          continuum::kappaFormName(p.gradient.form)));
    }
  } else {
    for (const char* key : {"continuum.phi", "continuum.kappa_phi"}) {
      if (scene.has(key)) {
        throw std::invalid_argument(fmt::format(
            "scene key {} needs continuum.flow_curve.model = \"surface\" (a curve without a "
            "density has no phi)", key));
      }
    }
    if (cs.model == ContinuumModel::kTwoField) {
      throw std::invalid_argument(
          "scene key continuum.model = \"two_field\" needs continuum.flow_curve.model = "
          "\"surface\" (allowed with this curve: auto, one_field)");
    }
  }
  if (!surfaceModel && hasFile == hasModel) {
    throw std::invalid_argument(
        "scene table continuum.flow_curve needs exactly one of model (an analytic curve: "
        "cubic, bump, herschel_bulkley, bagnold, composite) or file (a fit's flow_curve.json), "
        "or model = \"surface\" with file (a surface.json)");
  }
  if (surfaceModel) {
    // read above
  } else if (hasFile) {
    const std::string file = scene.string("continuum.flow_curve.file", "");
    const auto* table = scene.table().at_path("continuum.flow_curve").as_table();
    if (table != nullptr && table->size() > 1) {
      throw std::invalid_argument(
          "scene table continuum.flow_curve has file and parameters: the parameters come from the file");
    }
    const std::string path = scenePath(file);
    p.curve = loadFlowCurveFile(path);
    cs.curveSource = path;
  } else {
    const std::string model = scene.string("continuum.flow_curve.model", "");
    std::map<std::string, double> params;
    if (const auto* table = scene.table().at_path("continuum.flow_curve").as_table()) {
      for (const auto& [k, v] : *table) {
        const std::string key(k.str());
        if (key == "model") continue;
        params[key] = scene.real("continuum.flow_curve." + key, Range{-kInf, kInf});
      }
    }
    p.curve = continuum::makeFlowCurve(model, params, "scene key continuum.flow_curve");
  }
  p.rate = cs.rates.front();
  for (double rate : cs.rates) {
    continuum::SteadyProblem q = p;
    q.rate = rate;
    continuum::validateProblem(q);
  }
  return cs;
}

Json continuumCurveJson(const continuum::FlowCurve& curve) {
  Json j;
  j["model"] = curve.name();
  Json params = Json::object();
  for (const auto& [k, v] : curve.parameters()) params[k] = v;
  j["parameters"] = params;
  const auto [lo, hi] = curve.validRange();
  j["rate_range"] = {std::isfinite(lo) ? Json(lo) : Json(nullptr),
                     std::isfinite(hi) ? Json(hi) : Json(nullptr)};
  return j;
}

}  // namespace rheoband::coupling
