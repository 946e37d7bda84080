// The prediction and the measurement speak the same language: a continuum profile, analysed as
// if it were a measured particle profile by the band analysis, gives back the predicted fluid
// fraction, plateau rates and interface width (the tanh pair is the exact banded solution of the
// cubic curve), and the comparison table built from the two shows zero difference.
#include <gtest/gtest.h>

#include <cmath>

#include "continuum/flow_curve.hpp"
#include "continuum/steady.hpp"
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
