#include "continuum/flow_curve.hpp"
#include "continuum/number_text.hpp"

#include <cmath>
#include <algorithm>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace rheoband::continuum {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string formatNumber(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

struct Bound {
  double lo;
  bool loOpen;
  std::string describe() const { return std::string(loOpen ? "(" : "[") + formatNumber(lo) + ", inf)"; }
  bool contains(double v) const { return std::isfinite(v) && (loOpen ? v > lo : v >= lo); }
};
constexpr Bound kPositive{0.0, true};
constexpr Bound kNonNegative{0.0, false};

double take(const std::map<std::string, double>& p, const std::string& where,
            const std::string& model, const std::string& key, Bound bound,
            std::optional<double> fallback = std::nullopt) {
  auto it = p.find(key);
  double v;
  if (it == p.end()) {
    if (!fallback) {
      throw std::invalid_argument(where + "." + key + " is missing: flow-curve model \"" + model +
                                  "\" needs it");
    }
    v = *fallback;
  } else {
    v = it->second;
  }
  if (!bound.contains(v)) {
    throw std::invalid_argument(where + "." + key + " = " + formatNumber(v) +
                                " is outside the allowed range " + bound.describe());
  }
  return v;
}

}  // namespace

std::pair<double, double> FlowCurve::validRange() const { return {0.0, kInf}; }

CubicCurve::CubicCurve(double sigmaStar, double a, double delta, double gm)
    : sigmaStar_(sigmaStar), a_(a), delta_(delta), gm_(gm) {}
double CubicCurve::stress(double g) const {
  const double x = g - gm_;
  return sigmaStar_ + a_ * (x * x * x - delta_ * delta_ * x);
}
double CubicCurve::slope(double g) const {
  const double x = g - gm_;
  return a_ * (3.0 * x * x - delta_ * delta_);
}
std::map<std::string, double> CubicCurve::parameters() const {
  return {{"sigma_star", sigmaStar_}, {"a", a_}, {"delta", delta_}, {"g_m", gm_}};
}
// A cubic is a test curve, defined for any rate (its low band may even be negative).
std::pair<double, double> CubicCurve::validRange() const { return {-kInf, kInf}; }

BumpCurve::BumpCurve(double eta, double amplitude, double g0)
    : eta_(eta), amplitude_(amplitude), g0_(g0) {}
double BumpCurve::stress(double g) const { return eta_ * g + amplitude_ * g * std::exp(-g / g0_); }
double BumpCurve::slope(double g) const {
  return eta_ + amplitude_ * std::exp(-g / g0_) * (1.0 - g / g0_);
}
std::map<std::string, double> BumpCurve::parameters() const {
  return {{"eta", eta_}, {"A", amplitude_}, {"g0", g0_}};
}

HerschelBulkleyCurve::HerschelBulkleyCurve(double sigmaY, double k, double n,
                                           double regularization, double sigmaStatic, double gc)
    : sigmaY_(sigmaY), k_(k), n_(n), eps_(regularization), sigmaStatic_(sigmaStatic), gc_(gc) {}
double HerschelBulkleyCurve::stress(double g) const {
  if (g <= 0.0) return 0.0;
  const double core = sigmaY_ + k_ * std::pow(g, n_) + sigmaStatic_ * std::exp(-g / gc_);
  return eps_ > 0.0 ? core * -std::expm1(-g / eps_) : core;
}
double HerschelBulkleyCurve::slope(double g) const {
  if (g <= 0.0) return (sigmaY_ + sigmaStatic_) / eps_;
  const double coreSlope =
      k_ * n_ * std::pow(g, n_ - 1.0) - sigmaStatic_ / gc_ * std::exp(-g / gc_);
  if (!(eps_ > 0.0)) return coreSlope;
  const double core = sigmaY_ + k_ * std::pow(g, n_) + sigmaStatic_ * std::exp(-g / gc_);
  return coreSlope * -std::expm1(-g / eps_) + core * std::exp(-g / eps_) / eps_;
}
std::map<std::string, double> HerschelBulkleyCurve::parameters() const {
  return {{"sigma_y", sigmaY_}, {"k", k_}, {"n", n_}, {"regularization", eps_},
          {"overshoot", sigmaStatic_}, {"g_c", gc_}};
}
double HerschelBulkleyCurve::rateScale() const { return sigmaStatic_ > 0.0 ? gc_ : 1.0; }

BagnoldCurve::BagnoldCurve(double eta, double b) : eta_(eta), b_(b) {}
double BagnoldCurve::stress(double g) const { return eta_ * g + b_ * g * std::abs(g); }
double BagnoldCurve::slope(double g) const { return eta_ + 2.0 * b_ * std::abs(g); }
std::map<std::string, double> BagnoldCurve::parameters() const {
  return {{"eta", eta_}, {"B", b_}};
}

double AttractiveDecay::stress(double g) const {
  const double x = std::pow(std::max(g, 0.0) * tauA, m);
  return sigmaA / (1.0 + x);
}
double AttractiveDecay::slope(double g) const {
  if (!(g > 0.0)) return 0.0;
  const double x = std::pow(g * tauA, m);
  return -sigmaA * m * x / (g * (1.0 + x) * (1.0 + x));
}

CompositeCurve::CompositeCurve(double sigmaA, double tauA, double m, double eta, double b)
    : attractive_{sigmaA, tauA, m}, eta_(eta), b_(b) {}
double CompositeCurve::stress(double g) const {
  return attractive_.stress(g) + eta_ * g + b_ * g * std::abs(g);
}
double CompositeCurve::slope(double g) const {
  return attractive_.slope(g) + eta_ + 2.0 * b_ * std::abs(g);
}
std::map<std::string, double> CompositeCurve::parameters() const {
  return {{"sigma_a", attractive_.sigmaA}, {"tau_a", attractive_.tauA}, {"m", attractive_.m},
          {"eta", eta_}, {"B", b_}};
}

AttractivePowerCurve::AttractivePowerCurve(double sigmaA, double tauA, double m, double k, double n)
    : attractive_{sigmaA, tauA, m}, k_(k), n_(n) {}
double AttractivePowerCurve::stress(double g) const {
  return attractive_.stress(g) + k_ * std::pow(g, n_);
}
double AttractivePowerCurve::slope(double g) const {
  return attractive_.slope(g) + k_ * n_ * std::pow(g, n_ - 1.0);
}
std::map<std::string, double> AttractivePowerCurve::parameters() const {
  return {{"sigma_a", attractive_.sigmaA}, {"tau_a", attractive_.tauA}, {"m", attractive_.m},
          {"k", k_}, {"n", n_}};
}

RangedCurve::RangedCurve(std::shared_ptr<const FlowCurve> inner, double lo, double hi)
    : inner_(std::move(inner)), lo_(lo), hi_(hi) {}

const std::map<std::string, std::vector<ModelParameter>>& flowCurveModels() {
  static const std::map<std::string, std::vector<ModelParameter>> models = {
      {"cubic", {{"sigma_star", true, 0}, {"a", true, 0}, {"delta", true, 0}, {"g_m", true, 0}}},
      {"bump", {{"eta", true, 0}, {"A", true, 0}, {"g0", true, 0}}},
      {"herschel_bulkley",
       {{"sigma_y", true, 0}, {"k", true, 0}, {"n", true, 0}, {"regularization", false, 1e-3},
        {"overshoot", false, 0.0}, {"g_c", false, 1.0}}},
      {"bagnold", {{"B", true, 0}, {"eta", false, 0.0}}},
      {"composite",
       {{"sigma_a", true, 0}, {"tau_a", true, 0}, {"m", true, 0}, {"eta", false, 0.0},
        {"B", false, 0.0}}},
  };
  return models;
}

std::shared_ptr<const FlowCurve> makeFlowCurve(const std::string& model,
                                               const std::map<std::string, double>& p,
                                               const std::string& where) {
  const auto& models = flowCurveModels();
  auto known = models.find(model);
  if (known == models.end()) {
    std::string allowed;
    for (const auto& [name, unused] : models) allowed += (allowed.empty() ? "" : ", ") + name;
    throw std::invalid_argument(where + ".model = \"" + inputText(model) + "\" is not one of: " + allowed);
  }
  for (const auto& [key, unused] : p) {
    bool ok = false;
    for (const auto& param : known->second) ok = ok || param.name == key;
    if (!ok) {
      throw std::invalid_argument(where + "." + inputText(key) + " is not a parameter of flow-curve model \"" +
                                  model + "\"");
    }
  }
  auto t = [&](const std::string& key, Bound bound, std::optional<double> fallback = std::nullopt) {
    return take(p, where, model, key, bound, fallback);
  };
  const Bound any{-kInf, true};
  if (model == "cubic") {
    return std::make_shared<CubicCurve>(t("sigma_star", any), t("a", kPositive),
                                        t("delta", kPositive), t("g_m", any));
  }
  if (model == "bump") {
    return std::make_shared<BumpCurve>(t("eta", kPositive), t("A", kNonNegative),
                                       t("g0", kPositive));
  }
  if (model == "herschel_bulkley") {
    return std::make_shared<HerschelBulkleyCurve>(
        t("sigma_y", kNonNegative), t("k", kPositive), t("n", kPositive),
        t("regularization", kPositive, 1e-3), t("overshoot", kNonNegative, 0.0),
        t("g_c", kPositive, 1.0));
  }
  if (model == "bagnold") {
    return std::make_shared<BagnoldCurve>(t("eta", kNonNegative, 0.0), t("B", kPositive));
  }
  // composite
  const double eta = t("eta", kNonNegative, 0.0);
  const double b = t("B", kNonNegative, 0.0);
  if (eta + b <= 0.0) {
    throw std::invalid_argument(where + ".eta = 0 and " + where +
                                ".B = 0: model \"composite\" needs eta > 0 or B > 0 (a rising "
                                "repulsive branch)");
  }
  return std::make_shared<CompositeCurve>(t("sigma_a", kNonNegative), t("tau_a", kPositive),
                                          t("m", kPositive), eta, b);
}

}  // namespace rheoband::continuum
