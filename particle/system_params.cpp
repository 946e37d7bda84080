#include "particle/system_params.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace rheoband::particle {

long long smallCount(const SystemParams& p) { return (p.n + 1) / 2; }

double boxLength(const SystemParams& p) {
  const double nSmall = static_cast<double>(smallCount(p));
  const double nLarge = static_cast<double>(p.n - smallCount(p));
  const double area = std::numbers::pi * 0.25 * (nSmall + nLarge * p.sizeRatio * p.sizeRatio);
  return std::sqrt(area / p.phi);
}

double timeStepLimit(const SystemParams& p) {
  // Stiffest contact: two small disks, k = 2, reduced mass 1/2, so omega = 2 per contact; a disk
  // held by z = 4 contacts oscillates at 2 sqrt(z) = 4 and is damped at rate z b / m_red.
  // Velocity Verlet needs dt omega < 2 and dt rate < 2; half of the first, all of the second
  // (a guard against certain instability, not an accuracy criterion: see docs/benchmarks.md).
  constexpr double kContacts = 4.0;
  constexpr double kReducedMass = 0.5;
  const double omega = 2.0 * std::sqrt(kContacts);
  const double dampingLimit =
      p.damping > 0 ? 2.0 * kReducedMass / (kContacts * p.damping) : INFINITY;
  return std::min(0.5 * 2.0 / omega, dampingLimit);
}

void validate(const SystemParams& p, const IntegratorParams& ip) {
  if (p.n < 2) throw std::invalid_argument(fmt::format("system.n = {} must be at least 2", p.n));
  if (!(p.phi > 0 && p.phi <= 1.2)) {
    throw std::invalid_argument(fmt::format("system.phi = {} is outside (0, 1.2]", p.phi));
  }
  if (!(p.u >= 0 && p.u <= 0.5)) {
    throw std::invalid_argument(fmt::format("system.u = {} is outside [0, 0.5]", p.u));
  }
  if (!(p.damping >= 0)) {
    throw std::invalid_argument(fmt::format("system.damping = {} must be >= 0", p.damping));
  }
  const double limit = timeStepLimit(p);
  if (!(ip.dt > 0 && ip.dt <= limit)) {
    throw std::invalid_argument(fmt::format(
        "integrator.dt = {} is outside (0, {:.4g}]: the stability limit of the contact "
        "stiffness and damping b = {}",
        ip.dt, limit, p.damping));
  }
  if (!(ip.skin > 0)) {
    throw std::invalid_argument(fmt::format("integrator.skin = {} must be > 0", ip.skin));
  }
}

}  // namespace rheoband::particle
