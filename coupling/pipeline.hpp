#pragma once
// The main job, end to end: small-N flow curve -> constitutive fit -> continuum prediction for
// the large system's height (uncertainties by resampling the fit) -> large particle runs with
// band analysis -> comparison rate by rate. Each step writes its own directory under OUT and can
// be re-run alone with its own subcommand.
#include <string>
#include <vector>

#include "coupling/fit.hpp"
#include "coupling/scene.hpp"
#include "coupling/summary.hpp"
#include "coupling/surface_data.hpp"

namespace rheoband::coupling {

struct PredictionRequest {
  double height;                  // L of the large system
  std::vector<double> rates;      // applied mean rates
  double kappa;                   // constant gradient coefficient
  int draws = 20;                 // fit resamples for the uncertainties (0: none)
  std::uint64_t seed = 7;
  double budgetSeconds = 60.0;    // wall-time budget of the resampling
};

// Per rate: banded, selected_stress, rate_low, rate_high, fraction_high, interface_width (each
// {"mean": central value, "sem": spread over the resamples}), plus the central profile.
Json predictBands(const FittedCurve& fit, const PredictionRequest& request);

// With the scene key surface.phis the pipeline also measures the surface (`rheoband surface`)
// and predicts on it, with continuum.model (auto by default) choosing one field or two
// (docs/continuum.md); the rows are those of `predict` with fraction_high, selected_stress,
// phi_low, phi_high and interface_width as {"mean", "sem": the bootstrap's spread}.
Json predictOnSurface(const Scene& scene, const Surface& surface, const std::string& origin, double phiMean,
                      double height, const std::vector<double>& rates, double kappa);

// kappa giving the measured interface width at one rate: w scales as sqrt(kappa) at fixed
// flow curve, so one solve at a trial kappa fixes it; a second solve checks it.
double calibrateKappa(const FittedCurve& fit, double height, double rate, double measuredWidth,
                      double trialKappa);

// `comparison` rows from a prediction and a band summary (matched by rate).
Json compareRuns(const Json& prediction, const Json& band);

// Table cells: "mean ± sem" ("mean" without a sem, "-" without a mean), and a measured column
// over the seeds: the value when every seed bands, "mean ± sem (k/K banded)" when k of K do,
// "not banded (0/K)" when none does (row[value], row[bandedSeedsKey] of row["seeds"]).
std::string meanSemCell(const Json& j);
std::string measuredCell(const Json& row, const char* value, const char* bandedSeedsKey);

Json runPipeline(const Scene& scene, const std::string& outDir, bool fresh);

// The embedded default scene of `rheoband pipeline` (docs/pipeline.md records the search).
const char* defaultPipelineScene();

}  // namespace rheoband::coupling
