// The paper-parameter checks (coupling/paper_checks.hpp) on synthetic campaigns: every run of the
// plan gets numbers from closed-form curves whose verdict is known (a Bagnold line, an exact
// sigma/u = f(gdot/u) collapse, E = -u^2 z, z - 4 = zeta0 (phi - phi_J)^(1/2), ...), then one
// property is broken at a time; a missing run makes its checks pending. The plan itself is
// checked for its order, its windows and its cost.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>
#include <string>

#include "coupling/paper_campaign.hpp"
#include "coupling/paper_checks.hpp"

namespace rc = rheoband::coupling;

namespace {

constexpr double kPhiJ = 0.843;

// Tiny block errors: every difference the checks test is many sem wide.
rc::MeasuredValue exact(double x) { return {x, 1e-7 * std::abs(x) + 1e-15}; }

// A campaign whose every check passes. sigma/u, z and mu are functions of gdot/u alone below
// phi_J (an exact collapse), with the stress minimum and the mu peak at gdot/u = 1.5.
rc::PaperRunResult passingRun(const rc::PaperRunSpec& s) {
  rc::PaperRunResult r;
  r.spec = s;
  const double g = s.rate;
  double sigma = 0, pressure = 0, energy = 0, z = 0, mu = 0;
  if (s.u == 0.0 && s.phi < 0.7) {  // Bagnold
    sigma = 2.0 * g * g;
    mu = 0.4;
    pressure = sigma / mu;
    z = 0.1;
  } else if (s.u == 0.0) {  // the repulsive jamming scan
    const double d = s.phi - kPhiJ;
    z = d > 0 ? 4.0 + rc::kPaperZeta0 * std::sqrt(d) : 3.0;
    sigma = (d > 0 ? 0.5 * std::pow(d, rc::kPaperAlpha) : 1e-9) * (g > 5e-5 ? 1.01 : 1.0);
    energy = d > 0 ? 0.1 * std::pow(d, rc::kPaperBeta) : 1e-12;
    mu = 0.3;
    pressure = sigma / mu;
  } else if (s.phi > kPhiJ) {  // monotonic above phi_J
    sigma = 1e-3 + g;
    mu = 0.3;
    pressure = sigma / mu;
    z = 4.5;
    energy = 1e-4;
  } else {
    const double x = g / s.u;
    const double a = 0.2 + 0.1 * (s.phi - 0.6);
    sigma = s.u * (a * (1.0 - 0.3 * x * x / (x * x + 1.0)) + 0.001 * x * x);
    z = 4.2 - 0.4 * x / (1.0 + x);
    mu = 0.5 + 0.3 * std::exp(-std::pow(std::log(x / 1.5), 2));
    pressure = sigma / mu;
    if (std::abs(s.phi - 0.65) < 1e-9 && std::abs(x - 0.5) < 1e-9) pressure = -1e-5;  // the window
    energy = -s.u * s.u * z;
  }
  r.stress = exact(sigma);
  r.pressure = exact(pressure);
  r.energy = exact(energy);
  r.z = exact(z);
  r.zRep = exact(z / 2);
  r.zAtt = exact(z / 2);
  r.mu = exact(mu);
  return r;
}

rc::CampaignData campaign(const std::function<void(rc::PaperRunResult&)>& change = {}) {
  rc::CampaignData d;
  d.planned = rc::paperCampaign();
  for (const auto& s : d.planned) {
    d.finished.push_back(passingRun(s));
    if (change) change(d.finished.back());
  }
  return d;
}

}  // namespace

TEST(PaperChecks, EveryCheckPassesOnTheClosedFormCampaign) {
  const auto checks = rc::runPaperChecks(campaign());
  ASSERT_EQ(checks.size(), 10u);
  for (const auto& c : checks) {
    EXPECT_EQ(c.verdict, rc::Verdict::Pass) << c.name << ": " << rc::paperCheckJson(c).dump();
    EXPECT_EQ(c.runsFinished, c.runsPlanned) << c.name;
    EXPECT_GT(c.runsPlanned, 0) << c.name;
  }
}

TEST(PaperChecks, JammingFitRecoversTheExponentsOfTheSyntheticScan) {
  const rc::PaperCheck c = rc::checkPaperJamming(campaign());
  // (z - 4)^2 is exactly linear in phi above phi_J, so the fit returns the generating numbers.
  EXPECT_NEAR(c.measured["phi_J"].get<double>(), kPhiJ, 1e-9);
  EXPECT_NEAR(c.measured["zeta0"].get<double>(), rc::kPaperZeta0, 1e-7);
  EXPECT_NEAR(c.measured["alpha"].get<double>(), rc::kPaperAlpha, 1e-6);
  EXPECT_NEAR(c.measured["beta"].get<double>(), rc::kPaperBeta, 1e-6);
  EXPECT_NEAR(c.measured["sigma_change_1e-5_to_1e-4_max"].get<double>(), 0.01, 1e-9);
}

TEST(PaperChecks, JammingFailsWhenTheYieldStressIsLinearInDeltaPhi) {
  const auto d = campaign([](rc::PaperRunResult& r) {
    if (r.spec.u == 0.0 && r.spec.phi > kPhiJ) r.stress = exact(0.5 * std::pow(r.spec.phi - kPhiJ, 0.5));
  });
  const rc::PaperCheck c = rc::checkPaperJamming(d);
  EXPECT_NEAR(c.measured["alpha"].get<double>(), 0.5, 1e-6);
  EXPECT_EQ(c.verdict, rc::Verdict::Fail);
}

TEST(PaperChecks, BagnoldFailsOnAViscousLine) {
  const auto d = campaign([](rc::PaperRunResult& r) {
    if (r.spec.u == 0.0 && r.spec.phi < 0.7) r.stress = exact(2.0 * r.spec.rate);
  });
  EXPECT_EQ(rc::checkPaperBagnold(d).verdict, rc::Verdict::Fail);
}

TEST(PaperChecks, EnergyFailsWhenPairsSitAtHalfTheContactEnergy) {
  const auto d = campaign([](rc::PaperRunResult& r) {
    if (r.spec.u > 0) r.energy = exact(-0.5 * r.spec.u * r.spec.u * r.z.mean);
  });
  const rc::PaperCheck c = rc::checkEnergyU2z(d);
  EXPECT_EQ(c.verdict, rc::Verdict::Fail);
  EXPECT_NEAR(c.measured["per_phi"][0]["E_over_u2_z"]["mean"].get<double>(), -0.5, 1e-12);
}

TEST(PaperChecks, NegativePressureFailsWhenThePressureStaysPositive) {
  const auto d = campaign([](rc::PaperRunResult& r) {
    if (r.pressure.mean < 0) r.pressure = exact(1e-5);
  });
  EXPECT_EQ(rc::checkPaperNegativePressure(d).verdict, rc::Verdict::Fail);
}

TEST(PaperChecks, CollapseFailsWhenTheStressScalesAsUSquared) {
  const auto d = campaign([](rc::PaperRunResult& r) {
    if (r.spec.u > 5e-4) r.stress = exact(r.stress.mean * r.spec.u / 2e-4);
  });
  const rc::PaperCheck c = rc::checkPaperTauACollapse(d);
  EXPECT_EQ(c.verdict, rc::Verdict::Fail);
  EXPECT_NEAR(c.measured["max_sigma_hat_ratio"].get<double>(), 3.5, 1e-6);
  EXPECT_NEAR(c.measured["z_cross_factor"].get<double>(), 1.0, 1e-9);
}

TEST(PaperChecks, NonMonotonicFailsOnAMonotonicCurveBelowJamming) {
  const auto d = campaign([](rc::PaperRunResult& r) {
    if (r.spec.u > 0 && std::abs(r.spec.phi - 0.70) < 1e-9) r.stress = exact(1e-5 + r.spec.rate);
  });
  EXPECT_EQ(rc::checkPaperNonMonotonic(d).verdict, rc::Verdict::Fail);
  EXPECT_EQ(rc::checkYieldBelowPhiJ(d).verdict, rc::Verdict::Fail);  // sigma(0.70) < sigma(0.65)
}

TEST(PaperChecks, MuPeakFailsWhenThePeakIsTwoGridStepsAway) {
  const auto d = campaign([](rc::PaperRunResult& r) {
    if (r.spec.u > 0 && r.spec.phi < kPhiJ) {
      const double x = r.spec.rate / r.spec.u;
      r.mu = exact(0.5 + 0.3 * std::exp(-std::pow(std::log(x / 15.0), 2)));
    }
  });
  EXPECT_EQ(rc::checkMuPeak(d).verdict, rc::Verdict::Fail);
}

TEST(PaperChecks, ZAboveTheIsostaticBandFails) {
  const auto d = campaign([](rc::PaperRunResult& r) {
    if (r.spec.u > 0) r.z = exact(r.z.mean + 1.0);
  });
  EXPECT_EQ(rc::checkIsostaticZ(d).verdict, rc::Verdict::Fail);
}

TEST(PaperChecks, LowRatePlateauFailsWhenTheStressStillFalls) {
  const auto d = campaign([](rc::PaperRunResult& r) {
    if (r.spec.rate < 5e-6) r.stress = exact(0.5 * r.stress.mean);
  });
  EXPECT_EQ(rc::checkLowRatePlateau(d).verdict, rc::Verdict::Fail);
}

TEST(PaperChecks, AMissingRunLeavesItsChecksPendingAndOthersJudged) {
  rc::CampaignData d = campaign();
  // drop the most expensive run: phi 0.70 at 1e-6
  const auto it = std::find_if(d.finished.begin(), d.finished.end(),
                               [](const auto& r) { return r.spec.rate < 2e-6 && std::abs(r.spec.phi - 0.70) < 1e-9; });
  ASSERT_NE(it, d.finished.end());
  d.finished.erase(it);
  const auto checks = rc::runPaperChecks(d);
  for (const auto& c : checks) {
    if (c.name == "low_rate_plateau") {
      EXPECT_EQ(c.verdict, rc::Verdict::Pending);
      EXPECT_EQ(rc::paperCheckJson(c)["status"].get<std::string>(),
                "pending: " + std::to_string(c.runsPlanned - 1) + " of " + std::to_string(c.runsPlanned) + " runs");
    } else {
      EXPECT_EQ(c.verdict, rc::Verdict::Pass) << c.name;
    }
  }
}

TEST(PaperChecks, ADriftingRunIsNamedByEveryCheckThatReadsIt) {
  const auto d = campaign([](rc::PaperRunResult& r) {
    if (r.spec.u == 0.0 && r.spec.phi < 0.7 && r.spec.rate < 2e-3) r.stationary = false;
  });
  for (const auto& c : rc::runPaperChecks(d)) {
    const rc::Json j = rc::paperCheckJson(c);
    if (c.name == "bagnold")
      EXPECT_EQ(j["not_stationary"], rc::Json::array({"u0e+00_phi0.6500_rate1.00e-03_seed1"}));
    else
      EXPECT_TRUE(j["not_stationary"].empty()) << c.name;
  }
}

TEST(PaperChecks, CurveMinimumDepthIsTheSmallerSideMargin) {
  // lowest value at index 2; left margin (5 - 1)/hypot(1, 1), right (3 - 1)/hypot(1, 1)
  const std::vector<rc::CurveSample> curve = {{1, {4, 1}}, {2, {5, 1}}, {3, {1, 1}}, {4, {3, 1}}};
  const rc::CurveMinimum m = rc::curveMinimum(curve);
  EXPECT_EQ(m.index, 2u);
  EXPECT_DOUBLE_EQ(m.depthSigmas, 2.0 / std::sqrt(2.0));
  const std::vector<rc::CurveSample> rising = {{1, {1, 1}}, {2, {2, 1}}, {3, {3, 1}}};
  EXPECT_EQ(rc::curveMinimum(rising).depthSigmas, 0.0);
}

TEST(PaperCampaign, EveryStatePointOnceWithThePapersWindows) {
  const auto plan = rc::paperCampaign();
  std::set<std::string> keys;
  for (const auto& s : plan) {
    EXPECT_TRUE(keys.insert(s.key()).second) << s.key();
    EXPECT_EQ(s.n, 1000);
    EXPECT_EQ(s.damping, 2.0);
    EXPECT_TRUE(s.u == 0.0 || s.u == 2e-4 || s.u == 7e-4) << s.u;
    if (s.phi >= 0.80) {
      EXPECT_EQ(s.transientStrain, 2.0);
      EXPECT_EQ(s.measureStrain, 6.0);
    } else {
      EXPECT_EQ(s.transientStrain, 5.0);
      EXPECT_EQ(s.measureStrain, 10.0);
    }
  }
  // 8 phi x 9 rates at u = 2e-4, 4 low rates, 8 rates at 7e-4, 5 Bagnold, 10 x 2 jamming
  EXPECT_EQ(plan.size(), 72u + 4u + 8u + 5u + 20u);
}

TEST(PaperCampaign, StepsAreStrainOverRateTimesDtPlusTheRelaxation) {
  rc::PaperRunSpec s;
  s.rate = 1e-5;
  s.dt = 0.02;
  s.transientStrain = 2.0;
  s.measureStrain = 6.0;
  EXPECT_EQ(s.steps(), 1000 + 40000000);
  EXPECT_DOUBLE_EQ(s.particleSteps(), 1000.0 * (1000 + 40000000));
}

TEST(PaperCampaign, TheCheapestCheckIsCompleteFirstAndTheLowestRatesRunLast) {
  const auto plan = rc::paperCampaign();
  EXPECT_EQ(plan.front().group, "bagnold");
  EXPECT_LT(plan.back().rate, 5e-6);
  // The estimate's groups partition the plan.
  const auto e = rc::estimateCampaign(plan, 10.0);
  int runs = 0;
  double steps = 0;
  for (const auto& g : e.groups) {
    runs += g.runs;
    steps += g.particleSteps;
  }
  EXPECT_EQ(runs, static_cast<int>(plan.size()));
  EXPECT_DOUBLE_EQ(steps, e.particleSteps);
  EXPECT_NEAR(e.cpuHours, e.particleSteps * 10e-9 / 3600.0, 1e-12 * e.cpuHours);
}
