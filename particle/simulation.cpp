#include "particle/simulation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <limits>
#include <vector>

namespace rheoband::particle {

namespace {
// Steps between spatial sorts of the particle arrays (with a list build). The force sums follow
// the memory order, so the sorts happen at fixed steps: a restarted run sorts where the
// uninterrupted one did.
constexpr long long kReorderSteps = 1000;
constexpr std::size_t kDriftBlock = 512;  // particles per block of the drift loop

// Sum of per-particle values in id order: the result does not depend on memory order.
double sumById(const std::vector<double>& values, const ParticleState& s,
               std::vector<double>& scratch) {
  scratch.resize(values.size());
  for (std::size_t i = 0; i < values.size(); ++i)
    scratch[static_cast<std::size_t>(s.id[i])] = values[i];
  double total = 0.0;
  for (double v : scratch) total += v;
  return total;
}
}  // namespace

BlowUp::BlowUp(long long stepIndex, long long id, const std::string& what)
    : std::runtime_error(
          fmt::format("blow-up at step {} (particle id {}): {}", stepIndex, id, what)),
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
  computeForces(sample, list_.needsRebuild(state_, box_), 0.0, false);
}

void Simulation::computeForces(bool sample, bool rebuild, double halfKick, bool recordsCurrent) {
  const bool reorder = step_ % kReorderSteps == 0;
  if (rebuild || reorder) list_.build(state_, box_, reorder);
  recordsCurrent = recordsCurrent && !reorder;  // a reorder permutes the state, not the records
  if (sample) sums_.resize(state_.size());
  const ForceParams fp{system_.damping, rate_};
  PairForceResult result;
  auto& b = pairBuffer_;
  if (system_.u > 0) {
    const SoftAttraction pot{system_.u};
    result = sample ? computePairForces<SoftAttraction, true>(pot, fp, state_, box_, list_, b,
                                                              &sums_, halfKick)
                    : computePairForces<SoftAttraction, false, FastestKernel>(
                          pot, fp, state_, box_, list_, b, nullptr, halfKick, recordsCurrent);
  } else {
    const HarmonicRepulsion pot{};
    result = sample ? computePairForces<HarmonicRepulsion, true>(pot, fp, state_, box_, list_, b,
                                                                 &sums_, halfKick)
                    : computePairForces<HarmonicRepulsion, false, FastestKernel>(
                          pot, fp, state_, box_, list_, b, nullptr, halfKick, recordsCurrent);
  }
  if (result.brokenId >= 0 && overlapCheck_) {
    throw BlowUp(step_, result.brokenId, "overlap explosion (r/d_ij < 0.1); reduce integrator.dt");
  }
  if (result.nonFinite) checkFinite();
}

double Simulation::driftAndRemap() {
  const std::size_t n = state_.size();
  const double dt = integrator_.dt, half = 0.5 * dt;
  box_.setStrain(box_.strain() + rate_ * dt);
  const double length = box_.length();
  const double offset = box_.wrappedOffset();
  const double jump = rate_ * length;
  auto& s = state_;
  double* __restrict px = s.x.data();
  double* __restrict py = s.y.data();
  double* __restrict pvx = s.vx.data();
  double* __restrict pvy = s.vy.data();
  double* __restrict ux = s.unwrapX.data();
  double* __restrict uy = s.unwrapY.data();
  const double* __restrict pfx = s.fx.data();
  const double* __restrict pfy = s.fy.data();
  // displacement since the last list build, for the rebuild rule (no reference yet: rebuild)
  const bool measure = list_.referenceX() != nullptr && list_.referenceSize() == n;
  std::vector<double> noReference(measure ? 0 : 2 * n, 0.0);  // before the first build only
  const double* __restrict refX = measure ? list_.referenceX() : noReference.data();
  const double* __restrict refY = measure ? list_.referenceY() : noReference.data();
  double* __restrict cellShift = measure ? list_.cellShiftX() : noReference.data() + n;
  const double invLength = 1.0 / length, jumpDt = jump * dt;
  double* __restrict records = FastestKernel::kPacked ? pairBuffer_.records(n) : nullptr;
  double maxD2 = 0.0;
  int escaped = 0;
#pragma omp parallel num_threads(engineThreads(n)) reduction(| : escaped) reduction(max : maxD2)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t threadBegin = n * t / nt, threadEnd = n * (t + 1) / nt;
    // in blocks, so that the packed kernel's records are written from L1 right after the drift
    for (std::size_t begin = threadBegin; begin < threadEnd; begin += kDriftBlock) {
      const std::size_t end = std::min(threadEnd, begin + kDriftBlock);
      // Branch-free (the loop vectorizes); a shift by 0 leaves a value unchanged, so this is
      // exactly the branching form of the remap.
#pragma omp simd reduction(| : escaped) reduction(max : maxD2)
      for (std::size_t i = begin; i < end; ++i) {
        const double vxHalf = pvx[i] + half * pfx[i];
        const double vy = pvy[i] + half * pfy[i];
        double x = px[i] + dt * vxHalf;
        double y = py[i] + dt * vy;
        const double x0 = x;
        // Lees-Edwards remap: leaving through the top, the particle re-enters as the image below,
        // shifted back by the offset and slower by the velocity jump (LAMMPS "remap v").
        // net crossings of y so far: in the sheared plane the particle streams faster than its
        // image in the cell by that many velocity jumps
        const double images = std::nearbyint(uy[i] * invLength);
        const double crossed = (y >= length ? 1.0 : 0.0) - (y < 0.0 ? 1.0 : 0.0);
        y -= crossed * length;
        x -= crossed * offset;
        uy[i] += crossed * length;
        // after the remap x lies in [-L/2, 3L/2) unless the particle flew half a box in one step
        x -= ((x >= length ? 1.0 : 0.0) - (x < 0.0 ? 1.0 : 0.0)) * length;
        x -= (x >= length ? 1.0 : 0.0) * length;  // -tiny + L rounds to L
        // a particle that left the cell anyway (or became NaN) is a blow-up, reported below
        escaped |= static_cast<int>(!((y >= 0.0) & (y < length) & (x >= 0.0) & (x < length)));
        cellShift[i] += x0 - x;
        ux[i] += (x0 - x) + images * jumpDt;
        px[i] = x;
        py[i] = y;
        pvx[i] = vxHalf - crossed * jump;
        pvy[i] = vy;
        const double dx = x + cellShift[i] - refX[i], dy = y + uy[i] - refY[i];
        maxD2 = std::max(maxD2, dx * dx + dy * dy);
      }
      if constexpr (FastestKernel::kPacked) {
        for (std::size_t i = begin; i < end; ++i) {
          records[4 * i] = px[i];
          records[4 * i + 1] = py[i];
          records[4 * i + 2] = pvx[i];
          records[4 * i + 3] = pvy[i];
        }
      }
    }
  }
  if (!measure) maxD2 = std::numeric_limits<double>::infinity();
  if (escaped) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.vx[i]) || !std::isfinite(s.vy[i]) ||
          std::max(std::abs(s.vx[i]), std::abs(s.vy[i])) * dt >= 0.5 * length) {
        throw BlowUp(step_ + 1, s.id[i],
                     "a particle moved more than half a box length in one step");
      }
    }
    throw BlowUp(step_ + 1, -1, "a particle left the cell");
  }
  return maxD2;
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
  const double maxDisplacement2 = driftAndRemap();
  ++step_;
  // forces, then the closing half kick in the same pass (stops at a non-finite velocity)
  computeForces(sample, list_.needsRebuild(maxDisplacement2, box_), 0.5 * integrator_.dt, true);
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
