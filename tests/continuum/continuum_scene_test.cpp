// The continuum scene reader and the flow-curve files (coupling/continuum_scene.cpp): a curve
// from `rheoband fit` (read by the fit's own loader) is the same function as the analytic form.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <stdexcept>

#include "continuum/steady.hpp"
#include "coupling/continuum_scene.hpp"

namespace rheoband::coupling {
namespace {

std::string writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(ContinuumScene, FitFileIsTheSameCurveAsTheAnalyticForm) {
  // attractive_bagnold of the fit registry is sigma_a/(1 + (g tau_a)^m) + eta g + B g^2, the
  // continuum's "composite".
  const std::string file = writeTemp(
      "rheoband_fit_curve.json",
      R"({"model": "attractive_bagnold", "parameters": {"sigma_a": 1.0, "tau_a": 1.0, "m": 2.0,)"
      R"( "eta": 0.05, "B": 0.01}, "rate_range": [0.01, 50.0]})");
  const auto fitted = loadFlowCurveFile(file);
  const continuum::CompositeCurve analytic(1.0, 1.0, 2.0, 0.05, 0.01);
  for (double g : {0.02, 0.3, 0.7, 1.5, 4.0, 20.0}) {
    EXPECT_NEAR(fitted->stress(g), analytic.stress(g), 1e-13);
    EXPECT_NEAR(fitted->slope(g), analytic.slope(g), 1e-12);
  }
  // A yield stress (sigma(0+) = sigma_a): the fit is regularized by 1 - exp(-g/eps), eps = 1e-2 x
  // the lowest fitted rate, and admitted down to g = 0 for the solid band.
  EXPECT_EQ(fitted->validRange().first, 0.0);
  EXPECT_EQ(fitted->validRange().second, 50.0);
  EXPECT_DOUBLE_EQ(fitted->parameters().at("regularization"), 1e-4);
  EXPECT_NEAR(fitted->stress(1e-4), analytic.stress(1e-4) * (1.0 - std::exp(-1.0)), 1e-13);
  // The steady solve of the fit file equals that of an independently regularized analytic form.
  class Regularized final : public continuum::FlowCurve {
   public:
    explicit Regularized(const continuum::FlowCurve& c) : c_(c) {}
    double stress(double g) const override { return c_.stress(g) * -std::expm1(-g / 1e-4); }
    double slope(double g) const override {
      return c_.slope(g) * -std::expm1(-g / 1e-4) + c_.stress(g) * std::exp(-g / 1e-4) / 1e-4;
    }
    std::string name() const override { return "regularized composite"; }
    std::map<std::string, double> parameters() const override { return {}; }

   private:
    const continuum::FlowCurve& c_;
  };
  const auto pair = continuum::equalAreaPair(*fitted, continuum::Gradient{});
  ASSERT_TRUE(pair.has_value());
  EXPECT_LT(pair->rateLow, 1e-3);  // the solid band
  continuum::SteadyProblem p;
  p.curve = fitted;
  p.gradient.kappa0 = 1e-2;
  p.height = 5.0;
  p.rate = 0.5 * (pair->rateLow + pair->rateHigh);
  const auto a = continuum::solveSteady(p);
  p.curve = std::make_shared<Regularized>(analytic);
  const auto b = continuum::solveSteady(p);
  ASSERT_TRUE(a.banded) << a.message;
  ASSERT_TRUE(b.banded) << b.message;
  EXPECT_NEAR(a.selectedStress, b.selectedStress, 1e-10);
}

TEST(ContinuumScene, ReadsKeysAndRejectsBadCombinations) {
  const std::string base = R"(
[continuum]
height = 10.0
rates = [1.6, 2.4]
kappa = 1e-2
kappa_form = "dhont"
kappa_slope = 0.5
cells = 400
[continuum.flow_curve]
model = "cubic"
sigma_star = 1.0
a = 1.0
delta = 1.0
g_m = 2.0
)";
  const ContinuumScene cs = readContinuumScene(Scene::fromString(base));
  EXPECT_EQ(cs.rates, (std::vector<double>{1.6, 2.4}));
  EXPECT_EQ(cs.problem.height, 10.0);
  EXPECT_EQ(cs.problem.gradient.form, continuum::KappaForm::kDhont);
  EXPECT_EQ(cs.problem.gradient.kappaSlope, 0.5);
  EXPECT_EQ(cs.options.cells, 400);
  EXPECT_DOUBLE_EQ(cs.problem.curve->stress(3.0), 1.0);
  auto with = [&](const std::string& assignment) {
    Scene s = Scene::fromString(base);
    s.set(assignment);
    return s;
  };
  EXPECT_THROW(readContinuumScene(with("continuum.rate=2.0")), std::invalid_argument);  // both
  EXPECT_THROW(readContinuumScene(with("continuum.flow_curve.file=\"x.json\"")),
               std::invalid_argument);  // model and file
  EXPECT_THROW(readContinuumScene(with("continuum.cells=8")), std::invalid_argument);
  EXPECT_THROW(readContinuumScene(with("continuum.kappa_form=\"laplace\"")), std::invalid_argument);
  EXPECT_THROW(readContinuumScene(with("continuum.flow_curve.g0=1")), std::invalid_argument);
  try {
    readContinuumScene(with("continuum.kappa=-1"));
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "scene key continuum.kappa = -1 is outside the allowed range (0, inf)");
  }
}

}  // namespace
}  // namespace rheoband::coupling
