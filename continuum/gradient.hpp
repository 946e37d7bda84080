#pragma once
// The non-local (gradient) term of sigma_xy = sigma_loc(g) - [gradient term]. Which form is used
// decides the stress-selection rule (docs/continuum.md, "Derivations"):
//   constant    kappa g''            -> plain equal areas of sigma_loc - Sigma
//   dhont       kappa(g) g''         -> equal areas weighted by 1/kappa(g)
//   divergence  (kappa(g) g')'       -> equal areas weighted by kappa(g)
// with kappa(g) = kappa0 (1 + kappaSlope g).
#include <string>

namespace rheoband::continuum {

enum class KappaForm { kConstant, kDhont, kDivergence };

KappaForm kappaFormFromName(const std::string& name);  // "constant" | "dhont" | "divergence"
std::string kappaFormName(KappaForm form);

struct Gradient {
  double kappa0 = 1e-2;
  KappaForm form = KappaForm::kConstant;
  double kappaSlope = 0.0;  // ignored for the constant form

  double kappa(double g) const {
    return form == KappaForm::kConstant ? kappa0 : kappa0 * (1.0 + kappaSlope * g);
  }
  double kappaPrime(double /*g*/) const {
    return form == KappaForm::kConstant ? 0.0 : kappa0 * kappaSlope;
  }
  // The weight of the equal-area rule that this form implies.
  double areaWeight(double g) const {
    switch (form) {
      case KappaForm::kDhont: return 1.0 / kappa(g);
      case KappaForm::kDivergence: return kappa(g);
      case KappaForm::kConstant: break;
    }
    return 1.0;
  }
};

}  // namespace rheoband::continuum
