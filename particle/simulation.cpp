#include "particle/simulation.hpp"

#include <cmath>
#include <vector>

#include <fmt/format.h>

namespace rheoband::particle {

namespace {
constexpr long long kReorderEvery = 20;  // neighbour-list builds between spatial sorts

// Sum of per-particle values in id order: the result does not depend on memory order.
double sumById(const std::vector<double>& values, const ParticleState& s,
               std::vector<double>& scratch) {
  scratch.resize(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) scratch[static_cast<std::size_t>(s.id[i])] = values[i];
  double total = 0.0;
  for (double v : scratch) total += v;
  return total;
}
}  // namespace

BlowUp::BlowUp(long long stepIndex, long long id, const std::string& what)
    : std::runtime_error(fmt::format("blow-up at step {} (particle id {}): {}", stepIndex, id, what)),
      step(stepIndex),
      particleId(id) {}

Simulation::Simulation(const SystemParams& system, const IntegratorParams& integrator, double rate,
                       ParticleState state, double strain, long long step)
    : system_(system),
      integrator_(integrator),
      rate_(rate),
      state_(std::move(state)),
      box_(boxLength(system)),
      list_(system.u > 0 ? 1.0 + 2.0 * system.u : 1.0, integrator.skin),
      step_(step) {
  validate(system_, integrator_);
  box_.setStrain(strain);
}

void Simulation::setAffineVelocities() {
  const std::size_t n = state_.size();
  const double half = 0.5 * box_.length();
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += rate_ * (state_.y[i] - half);
  mean /= static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    state_.vx[i] = rate_ * (state_.y[i] - half) - mean;
    state_.vy[i] = 0.0;
  }
}

void Simulation::computeForces(bool sample) {
  if (list_.needsRebuild(state_, box_)) {
    const bool reorder = list_.builds() == 0 || ++rebuildsSinceReorder_ >= kReorderEvery;
    if (reorder) rebuildsSinceReorder_ = 0;
    list_.build(state_, box_, reorder);
  }
  if (sample) sums_.resize(state_.size());
  const ForceParams fp{system_.damping, rate_, system_.sizeRatio};
  long long broken = -1;
  if (system_.u > 0) {
    const SoftAttraction pot{system_.u};
    broken = sample ? computePairForces<SoftAttraction, true>(pot, fp, state_, box_, list_, &sums_)
                    : computePairForces<SoftAttraction, false>(pot, fp, state_, box_, list_, nullptr);
  } else {
    const HarmonicRepulsion pot{};
    broken = sample
                 ? computePairForces<HarmonicRepulsion, true>(pot, fp, state_, box_, list_, &sums_)
                 : computePairForces<HarmonicRepulsion, false>(pot, fp, state_, box_, list_, nullptr);
  }
  if (broken >= 0 && overlapCheck_) {
    throw BlowUp(step_, state_.id[static_cast<std::size_t>(broken)],
                 "overlap explosion (r/d_ij < 0.1); reduce integrator.dt");
  }
}

void Simulation::driftAndRemap() {
  const std::size_t n = state_.size();
  const double dt = integrator_.dt, half = 0.5 * dt;
  box_.setStrain(box_.strain() + rate_ * dt);
  const double length = box_.length();
  const double offset = box_.wrappedOffset();
  const double jump = rate_ * length;
  auto& s = state_;
  bool escaped = false;
#pragma omp parallel for schedule(static) reduction(|| : escaped) num_threads(engineThreads(n))
  for (std::size_t i = 0; i < n; ++i) {
    s.vx[i] += half * s.fx[i];
    s.vy[i] += half * s.fy[i];
    double x = s.x[i] + dt * s.vx[i];
    double y = s.y[i] + dt * s.vy[i];
    const double x0 = x;
    // Lees-Edwards remap: leaving through the top, the particle re-enters as the image below,
    // shifted back by the offset and slower by the velocity jump (LAMMPS "remap v").
    if (y >= length) {
      y -= length;
      x -= offset;
      s.vx[i] -= jump;
      s.unwrapY[i] += length;
    } else if (y < 0.0) {
      y += length;
      x += offset;
      s.vx[i] += jump;
      s.unwrapY[i] -= length;
    }
    // A particle that moved more than a box length in one step (or became NaN) is a blow-up;
    // flag it and stop after the loop.
    if (!(y >= 0.0 && y < length)) {
      escaped = true;
      y = 0.0;
    }
    x -= length * std::floor(x / length);
    if (x >= length) x -= length;  // floor of a value just below L rounds to L
    s.unwrapX[i] += x0 - x;
    s.x[i] = x;
    s.y[i] = y;
  }
  if (escaped) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.vx[i]) || !std::isfinite(s.vy[i]) ||
          std::abs(s.vy[i]) * dt >= length) {
        throw BlowUp(step_ + 1, s.id[i], "a particle moved more than a box length in one step");
      }
    }
    throw BlowUp(step_ + 1, -1, "a particle left the cell");
  }
}

void Simulation::kick() {
  const std::size_t n = state_.size();
  const double half = 0.5 * integrator_.dt;
  auto& s = state_;
  bool bad = false;
#pragma omp parallel for schedule(static) reduction(|| : bad) num_threads(engineThreads(n))
  for (std::size_t i = 0; i < n; ++i) {
    s.vx[i] += half * s.fx[i];
    s.vy[i] += half * s.fy[i];
    bad = bad || !std::isfinite(s.vx[i] + s.vy[i]);
  }
  if (bad) checkFinite();
}

void Simulation::checkFinite() const {
  const std::size_t n = state_.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(state_.vx[i]) || !std::isfinite(state_.vy[i]) ||
        !std::isfinite(state_.x[i]) || !std::isfinite(state_.y[i])) {
      throw BlowUp(step_, state_.id[i], "non-finite position or velocity");
    }
  }
}

void Simulation::step(bool sample) {
  driftAndRemap();
  ++step_;
  computeForces(sample);
  kick();  // stops the run at the first non-finite velocity
}

Thermo Simulation::thermo() const {
  const auto& s = state_;
  const std::size_t n = s.size();
  std::vector<double> scratch;
  const double area = box_.area();
  Thermo t{};
  const double wxx = sumById(sums_.virialXX, s, scratch);
  const double wxy = sumById(sums_.virialXY, s, scratch);
  const double wyx = sumById(sums_.virialYX, s, scratch);
  const double wyy = sumById(sums_.virialYY, s, scratch);
  // pressure tensor P_ab = (sum m c_a c_b + sum r_a F_b) / A; sigma_xy = -P_xy
  t.stressXYVirial = -0.5 * (wxy + wyx) / area;
  t.stressXXVirial = -wxx / area;
  t.stressYYVirial = -wyy / area;
  t.pressureVirial = 0.5 * (wxx + wyy) / area;
  std::vector<double> kxx(n), kxy(n), kyy(n);
  const double half = 0.5 * box_.length();
  for (std::size_t i = 0; i < n; ++i) {
    const double cx = s.vx[i] - rate_ * (s.y[i] - half);
    const double cy = s.vy[i];
    kxx[i] = cx * cx;
    kxy[i] = cx * cy;
    kyy[i] = cy * cy;
  }
  const double kx = sumById(kxx, s, scratch), ky = sumById(kyy, s, scratch);
  t.stressXYKinetic = -sumById(kxy, s, scratch) / area;
  t.stressXXKinetic = -kx / area;
  t.stressYYKinetic = -ky / area;
  t.pressureKinetic = 0.5 * (kx + ky) / area;
  const double count = static_cast<double>(n);
  t.energyPerParticle = sumById(sums_.energy, s, scratch) / count;
  t.zRepulsive = 2.0 * sumById(sums_.repulsive, s, scratch) / count;
  t.zAttractive = 2.0 * sumById(sums_.attractive, s, scratch) / count;
  t.granularTemperature = 0.5 * (kx + ky) / count;
  return t;
}

}  // namespace rheoband::particle
