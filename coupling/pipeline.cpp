#include "coupling/pipeline.hpp"
#include "continuum/two_field.hpp"
#include "coupling/surface_data.hpp"
#include "coupling/surface_sweep.hpp"
#include "coupling/continuum_prediction.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>

#include "continuum/steady.hpp"
#include "coupling/band.hpp"
#include "coupling/band_fraction.hpp"
#include "coupling/continuum_scene.hpp"
#include "coupling/default_scenes.hpp"
#include "coupling/ensemble.hpp"
#include "coupling/flowcurve.hpp"
#include "coupling/particle_scene.hpp"
#include "particle/system_params.hpp"

namespace rheoband::coupling {

namespace {

continuum::SteadyProblem problemFor(const FittedCurve& fit, double height, double kappa) {
  continuum::SteadyProblem p;
  p.curve = asContinuumCurve(std::make_unique<FittedCurve>(fit));
  p.gradient.kappa0 = kappa;
  p.height = height;
  return p;
}


const Json* findByRate(const Json& list, double rate) {
  for (const auto& p : list) {
    if (std::abs(p["rate"].get<double>() - rate) <= 1e-9 * rate) return &p;
  }
  return nullptr;
}

double meanOf(const Json& j) { return j.is_object() && j["mean"].is_number() ? j["mean"].get<double>() : NAN; }

}  // namespace

Json predictBands(const FittedCurve& fit, const PredictionRequest& request) {
  const auto central = continuum::solveSteadySweep(problemFor(fit, request.height, request.kappa),
                                                   request.rates);
  // resampled fits: the spread of each output is its uncertainty
  std::vector<std::vector<double>> fraction(request.rates.size()), stress(request.rates.size()),
      width(request.rates.size()), low(request.rates.size()), high(request.rates.size());
  int failed = 0, used = 0;
  const auto start = std::chrono::steady_clock::now();
  if (request.draws > 0 && fit.covariance().size() > 0) {
    for (const auto& draw : fit.resample(request.draws, request.seed)) {
      // A time budget: a resampled curve can send the solver into its slow relaxation fallback.
      // The draws used are reported; which ones are used does not depend on timing except here.
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
          request.budgetSeconds) {
        break;
      }
      ++used;
      try {
        continuum::SteadyOptions quick;
        quick.relaxationFallback = false;  // a draw Newton cannot solve counts as failed
        const auto results = continuum::solveSteadySweep(
            problemFor(draw, request.height, request.kappa), request.rates, quick);
        for (std::size_t k = 0; k < results.size(); ++k) {
          const auto& r = results[k];
          if (r.banded && !r.converged) {
            ++failed;
            continue;
          }
          // a draw whose curve does not band at this rate has fluid fraction 0 or 1
          fraction[k].push_back(r.banded ? r.fractionHigh : (request.rates[k] < r.rateLow ? 0.0 : 1.0));
          stress[k].push_back(r.selectedStress);
          if (r.banded) {
            width[k].push_back(r.interfaceWidth);
            low[k].push_back(r.rateLow);
            high[k].push_back(r.rateHigh);
          }
        }
      } catch (const std::exception&) {
        ++failed;  // e.g. a draw whose window left the data range
      }
    }
  }
  Json list = Json::array();
  for (std::size_t k = 0; k < central.size(); ++k) {
    const auto& r = central[k];
    Json j;
    j["rate"] = r.rate;
    j["banded"] = r.banded;
    j["message"] = r.message;
    j["selected_stress"] = meanSem(r.selectedStress, sampleStdDev(stress[k]));
    j["rate_low"] = meanSem(r.rateLow, sampleStdDev(low[k]));
    j["rate_high"] = meanSem(r.rateHigh, sampleStdDev(high[k]));
    j["fraction_high"] = meanSem(r.banded ? r.fractionHigh : 0.0, sampleStdDev(fraction[k]));
    j["interface_width"] = meanSem(r.banded ? r.interfaceWidth : NAN, sampleStdDev(width[k]));
    j["profile"] = {{"y", r.y}, {"g", r.g}};
    j["solver"] = {{"newton_iterations", r.newtonIterations}, {"cells", r.cells},
                   {"residual", r.residual}, {"wall_seconds", r.wallSeconds}};
    list.push_back(j);
  }
  Json out;
  out["height"] = request.height;
  out["kappa"] = request.kappa;
  out["draws"] = request.draws;
  out["draws_used"] = used;
  out["failed_draws"] = failed;
  out["predictions"] = list;
  return out;
}

double calibrateKappa(const FittedCurve& fit, double height, double rate, double measuredWidth,
                      double trialKappa) {
  continuum::SteadyProblem p = problemFor(fit, height, trialKappa);
  p.rate = rate;
  const auto trial = continuum::solveSteady(p);
  if (!trial.banded || !(trial.interfaceWidth > 0) || !(measuredWidth > 0)) {
    throw std::invalid_argument(fmt::format(
        "kappa calibration at rate {}: the prediction does not band or the measured width {} is "
        "not positive; give continuum.kappa",
        rate, measuredWidth));
  }
  return trialKappa * std::pow(measuredWidth / trial.interfaceWidth, 2);
}

namespace {

particle::MeanSem typedMeanSem(const Json& j) {
  if (j.is_number()) return {j.get<double>(), NAN};
  if (!j.is_object()) return {NAN, NAN};
  return {j.contains("mean") && j["mean"].is_number() ? j["mean"].get<double>() : NAN,
          j.contains("sem") && j["sem"].is_number() ? j["sem"].get<double>() : NAN};
}

Json statJson(const EnsembleStat& s) { return meanSem(s.mean, s.sem); }

Json optionalJson(const std::optional<bool>& v) { return v ? Json(*v) : Json(nullptr); }
Json optionalJson(const std::optional<long long>& v) { return v ? Json(*v) : Json(nullptr); }

bool bandedBy(const Json& point, const char* measure) {
  return point.contains(measure) && point[measure]["banded"].get<bool>();
}

// The per-seed values of `measure`.`key` of the seeds that band by `gate` (null for the others).
std::vector<particle::MeanSem> perSeedValues(const std::vector<const Json*>& runs, const char* gate,
                                             const char* measure, const char* key) {
  std::vector<particle::MeanSem> values;
  for (const Json* m : runs) {
    const bool use = bandedBy(*m, gate) && m->contains(measure) && (*m)[measure].contains(key);
    values.push_back(use ? typedMeanSem((*m)[measure][key]) : particle::MeanSem{NAN, NAN});
  }
  return values;
}

Json perSeedJson(const std::vector<particle::MeanSem>& values) {
  Json list = Json::array();
  for (const auto& v : values) list.push_back(std::isfinite(v.mean) ? Json(v.mean) : Json(nullptr));
  return list;
}

}  // namespace

Json compareRuns(const Json& prediction, const Json& band) {
  // the band points of each rate (one per seed), in the order of their first appearance
  std::vector<std::pair<double, std::vector<const Json*>>> byRate;
  for (const auto& m : band["points"]) {
    const double rate = m["rate"].get<double>();
    auto same = [&](const auto& entry) { return std::abs(entry.first - rate) <= 1e-9 * rate; };
    const auto it = std::find_if(byRate.begin(), byRate.end(), same);
    if (it == byRate.end()) {
      byRate.push_back({rate, {&m}});
    } else {
      it->second.push_back(&m);
    }
  }
  // A measure over several seeds: the seeds' mean (combineSeeds) when every seed bands by its
  // criteria, else none (a seed that does not band has no fraction to average).
  auto ensemble = [](const std::vector<const Json*>& runs, const char* measure, const char* key,
                     bool& allBanded, int& bandedSeeds) {
    std::vector<Json> values;
    bandedSeeds = 0;
    for (const Json* m : runs) {
      const Json& b = (*m)[measure];
      if (b["banded"].get<bool>()) {
        ++bandedSeeds;
        values.push_back(b[key]);
      }
    }
    allBanded = bandedSeeds == static_cast<int>(runs.size());
    return allBanded ? combineSeeds(values) : meanSem(NAN, NAN);
  };
  constexpr double kResolution = 0.05;  // the fraction difference a comparison must resolve
  Json rows = Json::array();
  for (const auto& [rate, runs] : byRate) {
    const Json* p = findByRate(prediction["predictions"], rate);
    if (p == nullptr) continue;
    bool banded = false;
    int bandedSeeds = 0;
    const Json measuredFraction = ensemble(runs, "band", "fraction_high", banded, bandedSeeds);
    Json row;
    row["rate"] = rate;
    row["predicted_banded"] = (*p)["banded"];
    row["measured_banded"] = banded;
    row["predicted_fraction"] = (*p)["fraction_high"];
    row["measured_fraction"] = measuredFraction;
    row["predicted_stress"] = (*p)["selected_stress"];
    std::vector<Json> stresses;
    for (const Json* m : runs) stresses.push_back((*m)["stress_xy"]);
    row["measured_stress"] = combineSeeds(stresses);
    row["predicted_width"] = (*p)["interface_width"];
    row["measured_width"] = ensemble(runs, "band", "interface_width", banded, bandedSeeds);
    const double df = meanOf(row["predicted_fraction"]) - meanOf(row["measured_fraction"]);
    row["fraction_difference"] = std::isfinite(df) ? Json(df) : Json(nullptr);
    row["seeds"] = runs.size();
    row["measured_banded_seeds"] = bandedSeeds;
    // the mean over the seeds that band, however many they are (the table shows "k/K banded")
    const particle::MeanSem predictedFraction = typedMeanSem((*p)["fraction_high"]);
    const EnsembleStat fractionBanded = ensembleOf(perSeedValues(runs, "band", "band", "fraction_high"));
    row["measured_fraction_banded"] = statJson(fractionBanded);
    const Decision fractionDecision = decide(predictedFraction, fractionBanded, kResolution);
    Json within = {{"fraction", optionalJson(fractionDecision.within2se)}};
    Json toResolve = {{"fraction", optionalJson(fractionDecision.seedsToResolve)}};
    // the model-free measure (coupling/band_fraction.hpp), beside the tanh-pair one
    if (runs.front()->contains("band_threshold")) {
      row["measured_fraction_threshold"] =
          ensemble(runs, "band_threshold", "fraction_high", banded, bandedSeeds);
      row["measured_banded_threshold"] = banded;
      row["measured_banded_threshold_seeds"] = bandedSeeds;
      const auto perSeed = perSeedValues(runs, "band_threshold", "band_threshold", "fraction_high");
      row["measured_fraction_threshold_per_seed"] = perSeedJson(perSeed);
      const double dt = meanOf(row["predicted_fraction"]) - meanOf(row["measured_fraction_threshold"]);
      row["fraction_difference_threshold"] = std::isfinite(dt) ? Json(dt) : Json(nullptr);
      const EnsembleStat thresholdBanded = ensembleOf(perSeed);
      row["measured_fraction_threshold_banded"] = statJson(thresholdBanded);
      const Decision d = decide(predictedFraction, thresholdBanded, kResolution);
      within["fraction_threshold"] = optionalJson(d.within2se);
      toResolve["fraction_threshold"] = optionalJson(d.seedsToResolve);
    }
    // band densities: predicted where the prediction has them (the two-field model), measured
    // over the seeds that band by the threshold measure (whose plateau bins they average)
    for (const char* side : {"low", "high"}) {
      const std::string key = std::string("phi_") + side;
      const particle::MeanSem predicted =
          p->contains(key) ? typedMeanSem((*p)[key]) : particle::MeanSem{NAN, NAN};
      row["predicted_" + key] = meanSem(predicted.mean, predicted.sem);
      const auto perSeed = perSeedValues(runs, "band_threshold", "band_density", key.c_str());
      const EnsembleStat measured = ensembleOf(perSeed);
      row["measured_" + key] = statJson(measured);
      row["measured_" + key + "_per_seed"] = perSeedJson(perSeed);
      within[key] = optionalJson(decide(predicted, measured, kResolution).within2se);
    }
    // what the bands' densities are made of: the particle phase's own area fraction and the
    // cavities (particle/observables/cavity_profile.hpp), and each band's normal stress
    for (const char* key : {"phi_material_low", "phi_material_high", "cavity_low", "cavity_high",
                            "normal_stress_low", "normal_stress_high"}) {
      if (!runs.front()->contains("band_density") || !(*runs.front())["band_density"].contains(key)) continue;
      const auto perSeed = perSeedValues(runs, "band_threshold", "band_density", key);
      row[std::string("measured_") + key] = statJson(ensembleOf(perSeed));
    }
    // the normal stress that balances across the bands: the prediction's selected pressure
    // against the runs' -sigma_yy (the two-field model only)
    if (p->contains("selected_pressure") && (*p)["selected_pressure"].is_number()) {
      row["predicted_pressure"] = (*p)["selected_pressure"];
      std::vector<particle::MeanSem> normal;  // per seed, every seed (banded or not)
      for (const Json* m : runs) {
        const particle::MeanSem yy =
            m->contains("stress_yy") ? typedMeanSem((*m)["stress_yy"]) : particle::MeanSem{NAN, NAN};
        normal.push_back({-yy.mean, yy.sem});
      }
      const EnsembleStat measuredPressure = ensembleOf(normal);
      row["measured_pressure"] = statJson(measuredPressure);
      const particle::MeanSem predictedPressure{(*p)["selected_pressure"].get<double>(), 0.0};
      within["pressure"] = optionalJson(decide(predictedPressure, measuredPressure, kResolution).within2se);
    }
    int drifting = 0;
    for (const Json* m : runs) {
      if (!m->contains("band_density")) continue;
      const Json& d = (*m)["band_density"];
      drifting += d["drifting_low"].get<bool>() || d["drifting_high"].get<bool>() ? 1 : 0;
    }
    row["measured_density_drifting_seeds"] = drifting;
    row["within_2se"] = within;
    row["seeds_to_resolve_0.05"] = toResolve;
    rows.push_back(row);
  }
  return rows;
}

std::string meanSemCell(const Json& j) {
  if (!j.is_object() || !j.contains("mean") || !j["mean"].is_number()) return "-";
  return j.contains("sem") && j["sem"].is_number()
             ? fmt::format("{:.4g} ± {:.2g}", j["mean"].get<double>(), j["sem"].get<double>())
             : fmt::format("{:.4g}", j["mean"].get<double>());
}

std::string measuredCell(const Json& row, const char* value, const char* bandedSeedsKey) {
  const int seeds = row["seeds"].get<int>();
  const int bandedSeeds = row.value(bandedSeedsKey, 0);
  if (bandedSeeds == 0) return fmt::format("not banded (0/{})", seeds);
  const std::string text = meanSemCell(row.contains(value) ? row[value] : Json());
  return bandedSeeds == seeds ? text : fmt::format("{} ({}/{} banded)", text, bandedSeeds, seeds);
}

Json predictOnSurface(const Scene& scene, const Surface& surface, const std::string& origin, double phiMean,
                      double height, const std::vector<double>& rates, double kappa) {
  ContinuumScene cs;
  cs.rates = rates;
  cs.problem.rate = rates.front();
  cs.problem.height = height;
  cs.problem.gradient.kappa0 = kappa;
  cs.surface = std::make_shared<const continuum::FlowSurface>(continuumSurfaceGrid(surface, origin));
  cs.curveSource = origin;
  cs.phiMean = phiMean;
  cs.problem.curve = std::make_shared<continuum::ConstantVolumeCurve>(cs.surface, cs.phiMean);
  readSurfaceModelKeys(scene, cs);
  Json prediction = predictContinuum(cs).summary;
  // the comparison reads {mean, sem}: the bootstrap's spread where the row has one
  for (Json& row : prediction["predictions"]) {
    auto spread = [&](const char* key) -> Json {
      const Json* boot = row.contains("bootstrap") ? &row["bootstrap"] : nullptr;
      if (boot == nullptr || !boot->contains(key)) return nullptr;
      const Json& sd = (*boot)[key]["sd"];
      return sd.is_number() ? sd : Json(nullptr);
    };
    for (const char* key : {"fraction_high", "selected_stress", "phi_low", "phi_high", "interface_width"}) {
      const Json value = row[key];
      row[key] = value.is_number() ? Json{{"mean", value}, {"sem", spread(key)}} : meanSem(NAN, NAN);
    }
  }
  return prediction;
}

const char* defaultPipelineScene() { return kPipelineDefaultScene; }

Json runPipeline(const Scene& scene, const std::string& outDir, bool fresh) {
  namespace fs = std::filesystem;
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const fs::path out(outDir);
  fs::create_directories(out);
  Json summary;
  summary["command"] = "pipeline";

  // 1. small-N flow curve
  std::fprintf(stderr, "pipeline: 1/5 flow curve\n");
  // A step whose summary was written for this very scene is reused (a killed pipeline resumes).
  auto reusable = [&](const fs::path& dir) -> std::optional<Json> {
    const fs::path file = dir / "summary.json";
    if (fresh || !fs::exists(file)) return std::nullopt;
    Json j = readJsonFile(file.string());
    const auto it = j.find("scene");
    if (it == j.end() || !it->is_string() || it->get<std::string>() != scene.toToml()) return std::nullopt;
    std::fprintf(stderr, "pipeline: reusing %s\n", file.c_str());
    return j;
  };
  const auto flowCached = reusable(out / "flowcurve");
  const Json flow = flowCached ? *flowCached : runFlowCurve(scene, (out / "flowcurve").string(), fresh);
  // 2. constitutive fit; the banding prediction needs an unstable window
  std::fprintf(stderr, "pipeline: 2/5 fit\n");
  // Without a robust unstable window the prediction is homogeneous flow: a result, not an error
  // (fit.require_window = true makes it an error).
  const FitOptions fitOptions = fitOptionsFromScene(scene);
  const FitReport report = runFit((out / "flowcurve").string(), (out / "fit").string(), fitOptions);
  const auto curve = loadFittedCurve((out / "fit" / "flow_curve.json").string());
  for (const ModelFit& f : report.fits) {
    if (f.model != report.bestNonMonotonic || !f.window || f.window->draws == 0) continue;
    if (f.window->fractionWithWindow < kMinWindowSupport) {
      std::fprintf(stderr,
                   "pipeline: warning: the unstable window of %s is in %.0f %% of %d resampled fits "
                   "(supported from %.0f %%): the prediction rests on a window the data do not "
                   "support\n",
                   f.model.c_str(), 100.0 * f.window->fractionWithWindow, f.window->draws,
                   100.0 * kMinWindowSupport);
    }
  }
  // 3. large-system height and the rates to compare
  const ParticleScene ps = readParticleScene(scene, true);
  particle::SystemParams large = ps.system;
  large.n = scene.integer("band.n", ps.system.n, closed(2, 2e8));
  const double height = particle::boxLength(large);
  std::vector<double> rates = scene.realList("band.rates", above(0.0));
  if (rates.empty()) throw std::invalid_argument("pipeline needs scene key band.rates (a list)");
  // 4. large runs with band analysis
  std::fprintf(stderr, "pipeline: 3/5 large runs (N = %lld)\n", large.n);
  const auto bandCached = reusable(out / "band");
  const Json band = bandCached ? *bandCached : runBand(scene, (out / "band").string(), fresh);
  // 5. prediction; kappa given, or calibrated on the measured interface at the first rate
  std::fprintf(stderr, "pipeline: 4/5 continuum prediction\n");
  PredictionRequest request{height, rates, 0.0,
                            static_cast<int>(scene.integer("predict.draws", 20, closed(0, 10000))),
                            static_cast<std::uint64_t>(scene.integer("predict.seed", 7, closed(0, 9e15)))};
  std::string kappaSource;
  std::vector<double> calibrationRates;
  if (scene.has("continuum.kappa")) {
    request.kappa = scene.real("continuum.kappa", above(0.0));
    kappaSource = "given (continuum.kappa)";
  } else {
    // Calibrated on the first large run that banded; kappa = 1 (interfaces of about a particle
    // diameter on these curves) when none did or the prediction does not band there.
    request.kappa = 1.0;
    kappaSource = "default 1 (not calibrated: no large run banded where the prediction bands)";
    for (const Json& point : band["points"]) {
      const double rate = point["rate"].get<double>();
      const double w = meanOf(point["band"]["interface_width"]);
      if (!point["band"]["banded"].get<bool>() || !(w > 0)) continue;
      try {
        request.kappa = calibrateKappa(*curve, height, rate, w, 1.0);
        kappaSource = fmt::format("calibrated on the measured interface width {:.4g} at rate {:.4g}", w, rate);
        calibrationRates.push_back(rate);
        break;
      } catch (const std::invalid_argument&) {
      }
    }
  }
  Json prediction;
  double surfaceCpu = 0.0;
  if (scene.has("surface.phis")) {
    // a measured surface around phi: the continuum model that the density coupling needs
    std::fprintf(stderr, "pipeline: 4/5 surface and continuum prediction\n");
    const auto surfaceCached = reusable(out / "surface");
    const fs::path surfaceDir = out / "surface";
    Surface surface;
    if (surfaceCached) {
      surface = readSurfaceFile((surfaceDir / "surface.json").string());
      surfaceCpu = (*surfaceCached)["cpu_seconds"].get<double>();
    } else {
      SurfaceResult measured = runSurface(scene, surfaceDir.string(), fresh);
      surface = std::move(measured.surface);
      surfaceCpu = measured.summary["cpu_seconds"].get<double>();
    }
    prediction = predictOnSurface(scene, surface, (surfaceDir / "surface.json").string(), ps.system.phi,
                                  height, rates, request.kappa);
  } else {
    prediction = predictBands(*curve, request);
  }
  prediction["kappa_source"] = kappaSource;
  prediction["calibration_rates"] = calibrationRates;
  prediction["flow_curve"] = {{"model", curve->model()}, {"parameters", curve->parameterMap()}};
  writeJsonFile((out / "predict").string(), prediction);
  // 6. comparison
  std::fprintf(stderr, "pipeline: 5/5 comparison\n");
  Json comparison = compareRuns(prediction, band);
  for (auto& row : comparison) {
    const double rate = row["rate"].get<double>();
    bool calibrated = false;
    for (double c : calibrationRates) calibrated = calibrated || std::abs(c - rate) < 1e-12 * rate;
    row["width_is_prediction"] = !calibrated;
  }
  const double smallCpu = flow["cpu_seconds"].get<double>();
  const double largeCpu = band["cpu_seconds"].get<double>();
  summary["comparison"] = comparison;
  summary["kappa"] = request.kappa;
  summary["kappa_source"] = kappaSource;
  summary["fit_best"] = report.best;
  summary["fit_model_used"] = curve->model();
  summary["height"] = height;
  summary["cpu_seconds"] = {{"flow_curve", smallCpu}, {"surface", surfaceCpu}, {"large_runs", largeCpu},
                            {"ratio", (smallCpu + surfaceCpu) / largeCpu}};
  summary["wall_seconds"] = std::chrono::duration<double>(Clock::now() - start).count();
  summary["scene"] = scene.toToml();
  writeJsonFile((out / "compare").string(), Json{{"comparison", comparison}});
  writeJsonFile(out.string(), summary);
  return summary;
}

}  // namespace rheoband::coupling
