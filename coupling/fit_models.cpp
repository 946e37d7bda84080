#include "coupling/fit_models.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>

#include "continuum/flow_curve.hpp"

namespace rheoband::coupling {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Weighted linear least squares of the stress on the given basis functions. Several forms are
// linear in all but one or two parameters; solving for the linear ones on a grid of the others
// gives starting points close to the optimum.
VectorXd linearFit(const std::vector<FlowPoint>& data, const VectorXd& sigma,
                   const std::vector<std::function<double(double)>>& basis) {
  const auto n = static_cast<Eigen::Index>(data.size());
  const auto q = static_cast<Eigen::Index>(basis.size());
  MatrixXd a(n, q);
  VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& p = data[static_cast<std::size_t>(i)];
    for (Eigen::Index j = 0; j < q; ++j)
      a(i, j) = basis[static_cast<std::size_t>(j)](p.rate) / sigma(i);
    b(i) = p.stress / sigma(i);
  }
  return a.colPivHouseholderQr().solve(b);
}

struct Scales {
  double gMin, gMax, sMax;
};
Scales scalesOf(const std::vector<FlowPoint>& data) {
  Scales s{data.front().rate, data.front().rate, 0.0};
  for (const auto& p : data) {
    s.gMin = std::min(s.gMin, p.rate);
    s.gMax = std::max(s.gMax, p.rate);
    s.sMax = std::max(s.sMax, std::abs(p.stress));
  }
  if (s.sMax == 0.0) s.sMax = 1.0;
  return s;
}

// A positive parameter needs a positive start: a linear solution below the floor is lifted to it.
double atLeast(double v, double floor) {
  return std::isfinite(v) && v > floor ? v : floor;
}

// Attraction times for the grid: 1/gdot for rates a little beyond the measured range.
std::vector<double> tauGrid(const Scales& s) {
  std::vector<double> taus;
  const int count = 9;
  taus.reserve(count);
  const double lo = std::log(s.gMin / 3.0);
  const double hi = std::log(s.gMax * 3.0);
  for (int i = 0; i < count; ++i) taus.push_back(std::exp(-(lo + (hi - lo) * i / (count - 1))));
  return taus;
}

// ---------------------------------------------------------------- Herschel-Bulkley
class HerschelBulkley final : public FlowModel {
 public:
  std::string name() const override { return "herschel_bulkley"; }
  std::string formula() const override { return "sigma_y + k*g^n"; }
  std::vector<std::string> parameterNames() const override { return {"sigma_y", "k", "n"}; }
  // sigma_y is left free (it may come out negative) so that data without a yield stress still
  // give a regular optimum with a meaningful error bar instead of a log-parameter at -inf.
  std::vector<bool> positive() const override { return {false, true, true}; }
  bool nonMonotonicForm() const override { return false; }
  // The continuum's form without its regularization (valid for g > 0).
  static continuum::HerschelBulkleyCurve curve(const VectorXd& t) {
    return continuum::HerschelBulkleyCurve(t(0), t(1), t(2), 0.0);
  }
  double stress(double g, const VectorXd& t) const override { return curve(t).stress(g); }
  double slope(double g, const VectorXd& t) const override { return curve(t).slope(g); }
  VectorXd gradient(double g, const VectorXd& t) const override {
    const double gn = std::pow(g, t(2));
    VectorXd d(3);
    d << 1.0, gn, t(1) * gn * std::log(g);
    return d;
  }
  std::vector<VectorXd> initialGuesses(const std::vector<FlowPoint>& data,
                                       const VectorXd& sigma) const override {
    const Scales s = scalesOf(data);
    std::vector<VectorXd> guesses;
    for (double n : {0.2, 0.35, 0.5, 0.75, 1.0, 1.5, 2.0}) {
      const VectorXd c = linearFit(
          data, sigma, {[](double) { return 1.0; }, [n](double g) { return std::pow(g, n); }});
      VectorXd t(3);
      t << c(0), atLeast(c(1), 1e-4 * s.sMax / std::pow(s.gMax, n)), n;
      guesses.push_back(t);
    }
    return guesses;
  }
};

// ---------------------------------------------------------------- Bagnold (+ viscous)
// Linear in its parameters, which are left free: the fit is then an exact linear least-squares
// problem and a negative eta is reported rather than hidden.
class Bagnold final : public FlowModel {
 public:
  explicit Bagnold(bool viscous) : viscous_(viscous) {}
  std::string name() const override { return viscous_ ? "bagnold_viscous" : "bagnold"; }
  std::string formula() const override { return viscous_ ? "B*g^2 + eta*g" : "B*g^2"; }
  std::vector<std::string> parameterNames() const override {
    return viscous_ ? std::vector<std::string>{"B", "eta"} : std::vector<std::string>{"B"};
  }
  std::vector<bool> positive() const override { return std::vector<bool>(viscous_ ? 2 : 1, false); }
  bool nonMonotonicForm() const override { return false; }
  continuum::BagnoldCurve curve(const VectorXd& t) const {
    return continuum::BagnoldCurve(viscous_ ? t(1) : 0.0, t(0));
  }
  double stress(double g, const VectorXd& t) const override { return curve(t).stress(g); }
  double slope(double g, const VectorXd& t) const override { return curve(t).slope(g); }
  VectorXd gradient(double g, const VectorXd& /*t*/) const override {
    VectorXd d(viscous_ ? 2 : 1);
    d(0) = g * g;
    if (viscous_) d(1) = g;
    return d;
  }
  std::vector<VectorXd> initialGuesses(const std::vector<FlowPoint>& data,
                                       const VectorXd& sigma) const override {
    std::vector<std::function<double(double)>> basis{[](double g) { return g * g; }};
    if (viscous_) basis.emplace_back([](double g) { return g; });
    return {linearFit(data, sigma, basis)};
  }

 private:
  bool viscous_;
};

// ---------------------------------------------------------------- attractive + repulsive
// sigma_a / (1 + (g tau_a)^m) + repulsive(g). The attractive plateau sigma_a decays once the
// shear breaks bonds faster than they form, g tau_a >~ 1; the repulsive branch rises. Value and
// slope are those of the continuum's Curve (parameters sigma_a, tau_a, m and the two of the rise).
template <class Curve>
class Attractive : public FlowModel {
 public:
  std::vector<bool> positive() const override { return std::vector<bool>(5, true); }
  std::vector<double> upperBounds() const override {
    std::vector<double> u(5, std::numeric_limits<double>::infinity());
    u[2] = kMaxAttractiveExponent;
    return u;
  }
  bool nonMonotonicForm() const override { return true; }
  double stress(double g, const VectorXd& t) const override { return curve(t).stress(g); }
  double slope(double g, const VectorXd& t) const override { return curve(t).slope(g); }
  VectorXd gradient(double g, const VectorXd& t) const override {
    const double x = g * t(1);
    const double q = std::pow(x, t(2));
    const double d = 1.0 + q;
    VectorXd grad(5);
    grad(0) = 1.0 / d;
    grad(1) = -t(0) * t(2) * q / (t(1) * d * d);
    grad(2) = -t(0) * q * std::log(x) / (d * d);
    repulsiveGradient(g, t, grad);
    return grad;
  }

 protected:
  static Curve curve(const VectorXd& t) { return Curve(t(0), t(1), t(2), t(3), t(4)); }
  virtual void repulsiveGradient(double g, const VectorXd& t, VectorXd& grad) const = 0;
};

// The continuum's "composite" curve.
class AttractiveBagnold final : public Attractive<continuum::CompositeCurve> {
 public:
  std::string name() const override { return "attractive_bagnold"; }
  std::string formula() const override { return "sigma_a/(1 + (g*tau_a)^m) + eta*g + B*g^2"; }
  std::vector<std::string> parameterNames() const override {
    return {"sigma_a", "tau_a", "m", "eta", "B"};
  }
  std::vector<VectorXd> initialGuesses(const std::vector<FlowPoint>& data,
                                       const VectorXd& sigma) const override {
    const Scales s = scalesOf(data);
    std::vector<VectorXd> guesses;
    for (double tau : tauGrid(s)) {
      for (double m : {1.0, 2.0, 4.0}) {
        const VectorXd c =
            linearFit(data, sigma,
                      {[tau, m](double g) { return 1.0 / (1.0 + std::pow(g * tau, m)); },
                       [](double g) { return g; }, [](double g) { return g * g; }});
        VectorXd t(5);
        t << atLeast(c(0), 1e-4 * s.sMax), tau, m, atLeast(c(1), 1e-4 * s.sMax / s.gMax),
            atLeast(c(2), 1e-4 * s.sMax / (s.gMax * s.gMax));
        guesses.push_back(t);
      }
    }
    return guesses;
  }

 protected:
  void repulsiveGradient(double g, const VectorXd& /*t*/, VectorXd& grad) const override {
    grad(3) = g;
    grad(4) = g * g;
  }
};

class AttractivePower final : public Attractive<continuum::AttractivePowerCurve> {
 public:
  std::string name() const override { return "attractive_power"; }
  std::string formula() const override { return "sigma_a/(1 + (g*tau_a)^m) + k*g^n"; }
  std::vector<std::string> parameterNames() const override {
    return {"sigma_a", "tau_a", "m", "k", "n"};
  }
  std::vector<VectorXd> initialGuesses(const std::vector<FlowPoint>& data,
                                       const VectorXd& sigma) const override {
    const Scales s = scalesOf(data);
    std::vector<VectorXd> guesses;
    for (double tau : tauGrid(s)) {
      for (double m : {1.0, 2.0, 4.0}) {
        for (double n : {0.5, 1.0, 2.0}) {
          const VectorXd c =
              linearFit(data, sigma,
                        {[tau, m](double g) { return 1.0 / (1.0 + std::pow(g * tau, m)); },
                         [n](double g) { return std::pow(g, n); }});
          VectorXd t(5);
          t << atLeast(c(0), 1e-4 * s.sMax), tau, m,
              atLeast(c(1), 1e-4 * s.sMax / std::pow(s.gMax, n)), n;
          guesses.push_back(t);
        }
      }
    }
    return guesses;
  }

 protected:
  void repulsiveGradient(double g, const VectorXd& t, VectorXd& grad) const override {
    const double gn = std::pow(g, t(4));
    grad(3) = gn;
    grad(4) = t(3) * gn * std::log(g);
  }
};

const std::vector<std::unique_ptr<FlowModel>>& registry() {
  static const auto models = [] {
    std::vector<std::unique_ptr<FlowModel>> m;
    m.push_back(std::make_unique<HerschelBulkley>());
    m.push_back(std::make_unique<Bagnold>(false));
    m.push_back(std::make_unique<Bagnold>(true));
    m.push_back(std::make_unique<AttractiveBagnold>());
    m.push_back(std::make_unique<AttractivePower>());
    return m;
  }();
  return models;
}

}  // namespace

const std::vector<std::string>& flowModelNames() {
  static const auto names = [] {
    std::vector<std::string> n;
    for (const auto& m : registry()) n.push_back(m->name());
    return n;
  }();
  return names;
}

const FlowModel& flowModel(std::string_view name) {
  for (const auto& m : registry())
    if (m->name() == name) return *m;
  throw std::invalid_argument(fmt::format("flow-curve model '{}' is unknown; allowed: {}", name,
                                          fmt::join(flowModelNames(), ", ")));
}

}  // namespace rheoband::coupling
