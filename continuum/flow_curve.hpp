#pragma once
// Local (homogeneous) flow curves sigma_loc(gdot): value and slope. Any curve the coupling's fits
// produce implements the same interface, so the solvers never know where a curve came from.
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace rheoband::continuum {

class FlowCurve {
 public:
  virtual ~FlowCurve() = default;
  virtual double stress(double g) const = 0;
  virtual double slope(double g) const = 0;  // d stress / d g
  virtual std::string name() const = 0;
  // The parameters as they were given (for summaries), including any regularization.
  virtual std::map<std::string, double> parameters() const = 0;
  // Rates where the curve may be trusted: [0, inf) for analytic forms, the data range for fits.
  virtual std::pair<double, double> validRange() const;
  // A rate scale of the curve (where its structure lives); scanning for extrema starts here.
  virtual double rateScale() const { return 1.0; }
};

// sigma = Sigma* + a [(g - g_m)^3 - delta^2 (g - g_m)] (docs/continuum.md, "Derivations").
class CubicCurve final : public FlowCurve {
 public:
  CubicCurve(double sigmaStar, double a, double delta, double gm);
  double stress(double g) const override;
  double slope(double g) const override;
  std::string name() const override { return "cubic"; }
  std::map<std::string, double> parameters() const override;
  std::pair<double, double> validRange() const override;
  double rateScale() const override { return gm_ + delta_; }

 private:
  double sigmaStar_, a_, delta_, gm_;
};

// sigma = eta g + A g exp(-g/g0): smooth, non-symmetric, non-monotonic when A is large enough.
class BumpCurve final : public FlowCurve {
 public:
  BumpCurve(double eta, double amplitude, double g0);
  double stress(double g) const override;
  double slope(double g) const override;
  std::string name() const override { return "bump"; }
  std::map<std::string, double> parameters() const override;
  double rateScale() const override { return g0_; }

 private:
  double eta_, amplitude_, g0_;
};

// Herschel-Bulkley sigma = sigma_y + k g^n, optionally with a static overshoot
// (sigma_s - sigma_y) exp(-g/g_c) that makes the flowing branch non-monotonic (a solid band at
// g -> 0 coexisting with a flowing one). The yield stress needs a regularization: the whole
// stress is multiplied by (1 - exp(-g/eps)) (Papanastasiou), eps = `regularization` > 0 in a
// scene. eps = 0 is the bare form for g > 0 (the fit's "herschel_bulkley").
class HerschelBulkleyCurve final : public FlowCurve {
 public:
  HerschelBulkleyCurve(double sigmaY, double k, double n, double regularization,
                       double sigmaStatic = 0.0, double gc = 1.0);
  double stress(double g) const override;
  double slope(double g) const override;
  std::string name() const override { return "herschel_bulkley"; }
  std::map<std::string, double> parameters() const override;
  double rateScale() const override;

 private:
  double sigmaY_, k_, n_, eps_, sigmaStatic_, gc_;
};

// Bagnold (inertial) branch with a viscous part: sigma = eta g + B g^2 (monotonic).
class BagnoldCurve final : public FlowCurve {
 public:
  BagnoldCurve(double eta, double b);
  double stress(double g) const override;
  double slope(double g) const override;
  std::string name() const override { return "bagnold"; }
  std::map<std::string, double> parameters() const override;

 private:
  double eta_, b_;
};

// The attractive plateau sigma_a / (1 + (g tau_a)^m), which decays once the shear breaks bonds
// faster than they form (g tau_a >~ 1): the first term of the composite forms below.
struct AttractiveDecay {
  double sigmaA, tauA, m;
  double stress(double g) const;  // 0 rates and below: sigma_a
  double slope(double g) const;   // 0 rates and below: 0
};

// Attractive branch decaying with rate on top of a repulsive rise:
// sigma = sigma_a / (1 + (g tau_a)^m) + eta g + B g^2 (docs/continuum.md, "Derivations"); the
// fit's "attractive_bagnold".
class CompositeCurve final : public FlowCurve {
 public:
  CompositeCurve(double sigmaA, double tauA, double m, double eta, double b);
  double stress(double g) const override;
  double slope(double g) const override;
  std::string name() const override { return "composite"; }
  std::map<std::string, double> parameters() const override;
  double rateScale() const override { return 1.0 / attractive_.tauA; }

 private:
  AttractiveDecay attractive_;
  double eta_, b_;
};

// The same attractive plateau on a power-law rise: sigma = sigma_a / (1 + (g tau_a)^m) + k g^n
// for g > 0; the fit's "attractive_power".
class AttractivePowerCurve final : public FlowCurve {
 public:
  AttractivePowerCurve(double sigmaA, double tauA, double m, double k, double n);
  double stress(double g) const override;
  double slope(double g) const override;
  std::string name() const override { return "attractive_power"; }
  std::map<std::string, double> parameters() const override;
  double rateScale() const override { return 1.0 / attractive_.tauA; }

 private:
  AttractiveDecay attractive_;
  double k_, n_;
};

// Restricts another curve to a data range (a fitted curve is trusted only where there was data).
class RangedCurve final : public FlowCurve {
 public:
  RangedCurve(std::shared_ptr<const FlowCurve> inner, double lo, double hi);
  double stress(double g) const override { return inner_->stress(g); }
  double slope(double g) const override { return inner_->slope(g); }
  std::string name() const override { return inner_->name(); }
  std::map<std::string, double> parameters() const override { return inner_->parameters(); }
  std::pair<double, double> validRange() const override { return {lo_, hi_}; }
  double rateScale() const override { return inner_->rateScale(); }

 private:
  std::shared_ptr<const FlowCurve> inner_;
  double lo_, hi_;
};

// The "table of parameters" hook: builds a curve from a model name and named parameters
// (the scene table continuum.flow_curve, or a fit file {"model": ..., "parameters": {...}}).
// Unknown models, missing or out-of-range parameters throw std::invalid_argument naming
// `where` (e.g. "continuum.flow_curve").
std::shared_ptr<const FlowCurve> makeFlowCurve(const std::string& model,
                                               const std::map<std::string, double>& parameters,
                                               const std::string& where = "flow curve");

// Parameter names of each model, required ones first; for scene-key registries and docs.
struct ModelParameter {
  std::string name;
  bool required;
  double fallback;
};
const std::map<std::string, std::vector<ModelParameter>>& flowCurveModels();

}  // namespace rheoband::continuum
