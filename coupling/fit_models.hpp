#pragma once
// Constitutive forms sigma(gdot) fitted to MD flow curves (docs/fitting.md). A form's value and
// slope d sigma / d gdot are those of the continuum's curve of the same form
// (continuum/flow_curve.hpp: HerschelBulkleyCurve, BagnoldCurve, CompositeCurve,
// AttractivePowerCurve); the fit adds the analytic gradient with respect to the parameters and
// deterministic initial guesses computed from the data for the multi-start fit. The forms are
// evaluated for gdot > 0 only; FittedCurve extends them to gdot <= 0.
#include <Eigen/Dense>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace rheoband::coupling {

// One measured point of a flow curve: the rate, the mean shear stress and its standard error.
struct FlowPoint {
  double rate = 0.0;
  double stress = 0.0;
  double sem = 0.0;
};

class FlowModel {
 public:
  virtual ~FlowModel() = default;
  virtual std::string name() const = 0;
  virtual std::string formula() const = 0;  // human-readable, for summaries
  virtual std::vector<std::string> parameterNames() const = 0;
  // True for parameters that must stay positive: the fit works with their logarithm.
  virtual std::vector<bool> positive() const = 0;
  // Upper bounds of positive parameters (infinity: none). A bounded one is fitted through
  // log(theta / (upper - theta)); the attractive exponent m is bounded so that a monotonic curve
  // cannot be fitted by an ever sharper step that leaves a spurious sliver of negative slope.
  virtual std::vector<double> upperBounds() const {
    return std::vector<double>(parameterNames().size(), std::numeric_limits<double>::infinity());
  }
  // True for forms built to be non-monotonic (an attractive branch decaying over tau_a).
  virtual bool nonMonotonicForm() const = 0;

  virtual double stress(double rate, const Eigen::VectorXd& theta) const = 0;
  virtual double slope(double rate, const Eigen::VectorXd& theta) const = 0;
  // d stress / d theta_j at one rate.
  virtual Eigen::VectorXd gradient(double rate, const Eigen::VectorXd& theta) const = 0;
  // Starting points for the multi-start fit; `sigma` holds the floored standard errors.
  virtual std::vector<Eigen::VectorXd> initialGuesses(const std::vector<FlowPoint>& data,
                                                      const Eigen::VectorXd& sigma) const = 0;

  int parameterCount() const { return static_cast<int>(parameterNames().size()); }
};

// The registry: "herschel_bulkley", "bagnold", "bagnold_viscous", "attractive_bagnold",
// "attractive_power". Unknown names throw std::invalid_argument naming the allowed ones.
const FlowModel& flowModel(std::string_view name);
// The upper bound of the attractive exponent m.
constexpr double kMaxAttractiveExponent = 10.0;
const std::vector<std::string>& flowModelNames();

}  // namespace rheoband::coupling
