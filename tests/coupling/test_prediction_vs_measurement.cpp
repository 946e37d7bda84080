// The prediction and the measurement speak the same language: a continuum profile, analysed as
// if it were a measured particle profile by the band analysis, gives back the predicted fluid
// fraction, plateau rates and interface width (the tanh pair is the exact banded solution of the
// cubic curve), and the comparison table built from the two shows zero difference.
#include <gtest/gtest.h>

#include <cmath>

#include "continuum/flow_curve.hpp"
#include "continuum/steady.hpp"
#include "coupling/ensemble.hpp"
#include "coupling/pipeline.hpp"
#include "particle/observables/band_analysis.hpp"

using namespace rheoband;

TEST(PredictionVsMeasurement, BandAnalysisOfAContinuumProfileRecoversThePrediction) {
  continuum::SteadyProblem p;
  p.curve = std::make_shared<continuum::CubicCurve>(1.0, 1.0, 1.0, 2.0);
  p.gradient.kappa0 = 2e-2;  // w = sqrt(2 kappa / a) / delta = 0.2
  p.height = 20.0;           // L / w = 100
  p.rate = 2.3;              // fluid fraction 0.65
  continuum::SteadyOptions opt;
  opt.cells = 4000;
  const auto r = continuum::solveSteady(p, opt);
  ASSERT_TRUE(r.banded);
  // the continuum profile as a measured local-rate profile (bins = the cells)
  const auto fit = particle::fitTanhPair(r.y, r.g, {}, p.height);
  ASSERT_TRUE(fit.converged);
  EXPECT_TRUE(fit.banded);
  EXPECT_NEAR(fit.fluidFraction, r.fractionHigh, 1e-6);
  EXPECT_NEAR(fit.gLow, r.rateLow, 1e-6);
  EXPECT_NEAR(fit.gHigh, r.rateHigh, 1e-6);
  EXPECT_NEAR(fit.interfaceWidth, r.interfaceWidth, 1e-5 * r.interfaceWidth);
  EXPECT_NEAR(fit.interfaceWidth, 0.2, 2e-4);  // and both equal the analytic w

  coupling::Json prediction = {{"predictions",
                                {{{"rate", p.rate},
                                  {"banded", true},
                                  {"fraction_high", coupling::meanSem(r.fractionHigh, 0.0)},
                                  {"selected_stress", coupling::meanSem(r.selectedStress, 0.0)},
                                  {"interface_width", coupling::meanSem(r.interfaceWidth, 0.0)}}}}};
  coupling::Json band = {{"points",
                          {{{"rate", p.rate},
                            {"stress_xy", coupling::meanSem(1.0, 0.0)},
                            {"band",
                             {{"banded", fit.banded},
                              {"fraction_high", coupling::meanSem(fit.fluidFraction, 0.0)},
                              {"interface_width", coupling::meanSem(fit.interfaceWidth, 0.0)}}}}}}};
  const auto rows = coupling::compareRuns(prediction, band);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_NEAR(rows[0]["fraction_difference"].get<double>(), 0.0, 1e-6);
  EXPECT_NEAR(rows[0]["predicted_stress"]["mean"].get<double>(), 1.0, 1e-10);  // Sigma*
}

// combineSeeds: the seeds' mean, with the larger of the seed-to-seed standard error and the
// combined run errors; values without a mean are left out.
TEST(PredictionVsMeasurement, SeedsCombineToTheirMeanWithTheLargerError) {
  using coupling::meanSem;
  const auto scattered = coupling::combineSeeds(
      {meanSem(0.1, 0.01), meanSem(0.2, 0.01), meanSem(0.3, 0.01), meanSem(NAN, NAN)});
  EXPECT_DOUBLE_EQ(scattered["mean"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(scattered["sem"].get<double>(), 0.1 / std::sqrt(3.0));  // sd 0.1 over sqrt 3
  const auto noisy = coupling::combineSeeds({meanSem(1.0, 1.0), meanSem(1.0, 1.0)});
  EXPECT_DOUBLE_EQ(noisy["mean"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(noisy["sem"].get<double>(), std::sqrt(2.0) / 2.0);  // no scatter: run errors
  const auto single = coupling::combineSeeds({meanSem(0.4, 0.03)});
  EXPECT_DOUBLE_EQ(single["sem"].get<double>(), 0.03);
  EXPECT_TRUE(coupling::combineSeeds({meanSem(NAN, NAN)})["mean"].is_null());
}

// Several seeds per rate (band.seeds): compare averages each rate's seeds, in the order band
// writes them (seed by seed); a rate where one seed does not band has no measured fraction.
TEST(PredictionVsMeasurement, CompareAveragesTheSeedsOfEachRate) {
  using coupling::meanSem;
  coupling::Json prediction = {{"predictions", coupling::Json::array()}};
  for (double rate : {5e-4, 1e-3}) {
    prediction["predictions"].push_back({{"rate", rate},
                                         {"banded", true},
                                         {"fraction_high", meanSem(0.2, 0.02)},
                                         {"selected_stress", meanSem(9e-4, 1e-5)},
                                         {"interface_width", meanSem(5.0, 0.5)}});
  }
  auto point = [](double rate, double fraction, bool banded, double stress) {
    const coupling::Json measure = {{"banded", banded},
                                    {"fraction_high", meanSem(fraction, 0.01)},
                                    {"interface_width", meanSem(4.0, 0.1)}};
    return coupling::Json{{"rate", rate},
                          {"stress_xy", meanSem(stress, 1e-6)},
                          {"band", measure},
                          {"band_threshold", measure}};
  };
  coupling::Json band = {{"points",
                          {point(5e-4, 0.16, true, 8.8e-4), point(1e-3, 0.38, true, 9.5e-4),
                           point(5e-4, 0.12, true, 8.4e-4), point(1e-3, 0.39, false, 9.4e-4),
                           point(5e-4, 0.32, true, 9.0e-4), point(1e-3, 0.26, true, 9.6e-4)}}};
  const auto rows = coupling::compareRuns(prediction, band);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["seeds"].get<int>(), 3);
  EXPECT_TRUE(rows[0]["measured_banded"].get<bool>());
  EXPECT_NEAR(rows[0]["measured_fraction_threshold"]["mean"].get<double>(), 0.2, 1e-15);
  const double sd = std::sqrt((0.04 * 0.04 + 0.08 * 0.08 + 0.12 * 0.12) / 2.0);
  EXPECT_NEAR(rows[0]["measured_fraction_threshold"]["sem"].get<double>(), sd / std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(rows[0]["fraction_difference_threshold"].get<double>(), 0.0, 1e-15);
  EXPECT_NEAR(rows[0]["measured_stress"]["mean"].get<double>(), 8.7333333333333333e-4, 1e-18);
  EXPECT_EQ(rows[0]["measured_fraction_threshold_per_seed"].size(), 3u);
  // rate 1e-3: the second seed does not band
  EXPECT_FALSE(rows[1]["measured_banded"].get<bool>());
  EXPECT_EQ(rows[1]["measured_banded_seeds"].get<int>(), 2);
  EXPECT_TRUE(rows[1]["measured_fraction"]["mean"].is_null());
  EXPECT_TRUE(rows[1]["fraction_difference"].is_null());
  EXPECT_TRUE(rows[1]["measured_fraction_threshold_per_seed"][1].is_null());
}

// Ensemble statistics and the decision, on an exact case: three seeds 0.16, 0.12, 0.32 (sd^2 =
// 0.0112) against a prediction of 0.2 +- 0.02; (2 sd / 0.05)^2 = 17.92 seeds resolve 0.05.
TEST(EnsembleDecision, MeanScatterWithinTwoErrorsAndSeedsToResolve) {
  const coupling::EnsembleStat s = coupling::ensembleOf({{0.16, 0.01}, {0.12, 0.01}, {0.32, 0.01}, {NAN, NAN}});
  EXPECT_EQ(s.seeds, 3u);
  EXPECT_NEAR(s.mean, 0.2, 1e-16);
  EXPECT_NEAR(s.sd, std::sqrt(0.0112), 1e-16);
  EXPECT_NEAR(s.sem, std::sqrt(0.0112 / 3.0), 1e-16);
  const auto close = coupling::decide({0.2, 0.02}, s, 0.05);
  ASSERT_TRUE(close.within2se.has_value());
  EXPECT_TRUE(*close.within2se);
  ASSERT_TRUE(close.seedsToResolve.has_value());
  EXPECT_EQ(*close.seedsToResolve, 18);
  // 0.3 away: more than 2 sqrt(0.02^2 + 0.0112 / 3) = 0.129
  EXPECT_FALSE(*coupling::decide({0.5, 0.02}, s, 0.05).within2se);
  // 0.12 away with sem 0.06 and 0.02: 2 sqrt(0.004) = 0.1265, just within
  const coupling::EnsembleStat two = coupling::ensembleOf({{0.38, 0.01}, {0.26, 0.01}});
  EXPECT_TRUE(*coupling::decide({0.2, 0.02}, two, 0.05).within2se);
  EXPECT_EQ(*coupling::decide({0.2, 0.02}, two, 0.05).seedsToResolve, 12);  // 1600 x 0.0072 = 11.52
  // one seed: no scatter, so no seed count; no prediction: no decision
  const coupling::EnsembleStat one = coupling::ensembleOf({{0.3, 0.01}});
  EXPECT_FALSE(coupling::decide({0.3, 0.02}, one, 0.05).seedsToResolve.has_value());
  EXPECT_FALSE(coupling::decide({NAN, NAN}, s, 0.05).within2se.has_value());
  // seeds that agree to 1e-4: two are enough
  EXPECT_EQ(*coupling::decide({0.3, 0.0}, coupling::ensembleOf({{0.3, 0.0}, {0.3001, 0.0}}), 0.05).seedsToResolve, 2);
}

// compare rows on a synthetic ensemble (three seeds at two rates): band densities predicted where
// the prediction has them and null where it has not (the one-field prediction), measured over the
// seeds that band by the threshold measure; the mean over the banded seeds when one does not band;
// the decision per quantity; the seeds whose densities drift.
TEST(PredictionVsMeasurement, CompareRowsCarryDensitiesAndDecisions) {
  using coupling::meanSem;
  coupling::Json prediction = {{"predictions",
                                {{{"rate", 5e-4},
                                  {"banded", true},
                                  {"fraction_high", meanSem(0.2, 0.02)},
                                  {"selected_stress", meanSem(9e-4, 1e-5)},
                                  {"interface_width", meanSem(5.0, 0.5)},
                                  {"phi_low", meanSem(0.70, 0.002)},
                                  {"phi_high", meanSem(0.64, 0.003)}},
                                 {{"rate", 1e-3},
                                  {"banded", true},
                                  {"fraction_high", meanSem(0.2, 0.02)},
                                  {"selected_stress", meanSem(9e-4, 1e-5)},
                                  {"interface_width", meanSem(5.0, 0.5)}}}}};
  auto point = [](double rate, double fraction, bool banded, double phiLow, double phiHigh, bool drift) {
    const coupling::Json measure = {{"banded", banded},
                                    {"fraction_high", meanSem(fraction, 0.01)},
                                    {"interface_width", meanSem(4.0, 0.1)}};
    return coupling::Json{{"rate", rate},
                          {"stress_xy", meanSem(9e-4, 1e-6)},
                          {"band", measure},
                          {"band_threshold", measure},
                          {"band_density",
                           {{"phi_low", meanSem(phiLow, 0.001)},
                            {"phi_high", meanSem(phiHigh, 0.001)},
                            {"drifting_low", false},
                            {"drifting_high", drift}}}};
  };
  coupling::Json band = {{"points",
                          {point(5e-4, 0.16, true, 0.70, 0.63, false), point(1e-3, 0.38, true, 0.71, 0.66, true),
                           point(5e-4, 0.12, true, 0.69, 0.62, false), point(1e-3, 0.39, false, 0.70, 0.68, false),
                           point(5e-4, 0.32, true, 0.71, 0.65, true), point(1e-3, 0.26, true, 0.72, 0.64, false)}}};
  const auto rows = coupling::compareRuns(prediction, band);
  ASSERT_EQ(rows.size(), 2u);
  const auto& a = rows[0];
  EXPECT_EQ(a["predicted_phi_low"], meanSem(0.70, 0.002));
  EXPECT_EQ(a["predicted_phi_high"], meanSem(0.64, 0.003));
  EXPECT_NEAR(a["measured_phi_low"]["mean"].get<double>(), 0.70, 1e-15);
  EXPECT_NEAR(a["measured_phi_low"]["sem"].get<double>(), 0.01 / std::sqrt(3.0), 1e-15);
  const double highMean = (0.63 + 0.62 + 0.65) / 3.0;
  EXPECT_NEAR(a["measured_phi_high"]["mean"].get<double>(), highMean, 1e-15);
  EXPECT_EQ(a["measured_phi_high_per_seed"], coupling::Json({0.63, 0.62, 0.65}));
  EXPECT_TRUE(a["within_2se"]["phi_low"].get<bool>());
  EXPECT_TRUE(a["within_2se"]["phi_high"].get<bool>());  // 0.0067 against 2 x 0.0093
  EXPECT_TRUE(a["within_2se"]["fraction_threshold"].get<bool>());
  EXPECT_EQ(a["seeds_to_resolve_0.05"]["fraction_threshold"].get<int>(), 18);
  EXPECT_EQ(a["seeds_to_resolve_0.05"]["fraction"].get<int>(), 18);
  EXPECT_EQ(a["measured_density_drifting_seeds"].get<int>(), 1);
  const auto& b = rows[1];
  EXPECT_TRUE(b["predicted_phi_low"]["mean"].is_null());  // the one-field prediction has none
  EXPECT_TRUE(b["within_2se"]["phi_low"].is_null());
  EXPECT_TRUE(b["measured_fraction_threshold"]["mean"].is_null());  // a seed does not band
  EXPECT_EQ(b["measured_banded_threshold_seeds"].get<int>(), 2);
  EXPECT_NEAR(b["measured_fraction_threshold_banded"]["mean"].get<double>(), 0.32, 1e-15);
  EXPECT_NEAR(b["measured_fraction_threshold_banded"]["sem"].get<double>(), 0.06, 1e-15);
  EXPECT_TRUE(b["within_2se"]["fraction_threshold"].get<bool>());  // 0.12 against 0.1265
  EXPECT_EQ(b["seeds_to_resolve_0.05"]["fraction_threshold"].get<int>(), 12);
  EXPECT_NEAR(b["measured_phi_low"]["mean"].get<double>(), 0.715, 1e-15);  // seeds 1 and 3
  EXPECT_TRUE(b["measured_phi_low_per_seed"][1].is_null());
  EXPECT_EQ(b["measured_density_drifting_seeds"].get<int>(), 1);
}

// The printed table's measured cells are never empty: every seed banded gives the ensemble,
// some give the mean over those with their count, none says so.
TEST(PredictionVsMeasurement, MeasuredCellsSayHowManySeedsBanded) {
  using coupling::meanSem;
  coupling::Json row = {{"seeds", 2},
                        {"measured_banded_seeds", 2},
                        {"measured_fraction_banded", meanSem(0.384, 0.049)}};
  EXPECT_EQ(coupling::measuredCell(row, "measured_fraction_banded", "measured_banded_seeds"), "0.384 ± 0.049");
  row["measured_banded_seeds"] = 1;
  row["measured_fraction_banded"] = meanSem(0.378, 0.02);
  EXPECT_EQ(coupling::measuredCell(row, "measured_fraction_banded", "measured_banded_seeds"),
            "0.378 ± 0.02 (1/2 banded)");
  row["measured_banded_seeds"] = 0;
  EXPECT_EQ(coupling::measuredCell(row, "measured_fraction_banded", "measured_banded_seeds"), "not banded (0/2)");
  EXPECT_EQ(coupling::meanSemCell(meanSem(NAN, NAN)), "-");
  EXPECT_EQ(coupling::meanSemCell(meanSem(9.12e-4, NAN)), "0.000912");
}
