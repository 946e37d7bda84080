#include "particle/simulation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <cmath>
#include <limits>
#include <vector>

#include "particle/drift.hpp"
#include "particle/thread_team.hpp"

namespace rheoband::particle {

namespace {
// Steps between spatial sorts of the particle arrays (with a list build). The force sums follow
// the memory order, so the sorts happen at fixed steps: a restarted run sorts where the
// uninterrupted one did.
constexpr long long kReorderSteps = 1000;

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
  ParticleState& s = mutableState();  // (the state is current between public calls)
  const std::size_t n = s.size();
  const double half = 0.5 * box_.length();
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += rate_ * (s.y[i] - half);
  mean /= static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    s.vx[i] = rate_ * (s.y[i] - half) - mean;
    s.vy[i] = 0.0;
  }
}

void Simulation::syncState() {
  if (stateCurrent_) return;
  auto& s = state_;
  const std::size_t n = s.size();
  const double* __restrict records = pairBuffer_.records();
  const double* __restrict force = pairBuffer_.force.data();
  const double halfKick = kickPending_ ? 0.5 * integrator_.dt : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    s.x[i] = records[4 * i];
    s.y[i] = records[4 * i + 1];
    s.vx[i] = records[4 * i + 2];
    s.vy[i] = records[4 * i + 3];
    s.fx[i] = force[2 * i];
    s.fy[i] = force[2 * i + 1];
    if (kickPending_) {  // the closing kick the next drift would apply first
      s.vx[i] += halfKick * s.fx[i];
      s.vy[i] += halfKick * s.fy[i];
    }
  }
  stateCurrent_ = true;
}

void Simulation::packRecords() {
  syncState();
  const auto& s = state_;
  const std::size_t n = s.size();
  double* __restrict records = pairBuffer_.records(n);
  pairBuffer_.force.resize(2 * n);
  double* __restrict force = pairBuffer_.force.data();
  for (std::size_t i = 0; i < n; ++i) {
    records[4 * i] = s.x[i];
    records[4 * i + 1] = s.y[i];
    records[4 * i + 2] = s.vx[i];
    records[4 * i + 3] = s.vy[i];
    force[2 * i] = s.fx[i];
    force[2 * i + 1] = s.fy[i];
  }
  recordsCurrent_ = true;
  kickPending_ = false;
}

void Simulation::computeForces(bool sample) {
  // from the state as it is (velocities at the step, no kick): the records are re-read
  recordsCurrent_ = false;
  computeForces(sample, list_.needsRebuild(state_, box_), 0.0);
  syncState();
}

void Simulation::computeForces(bool sample, bool rebuild, double halfKick) {
  const bool reorder = step_ % kReorderSteps == 0;
  if (rebuild || reorder) {
    syncState();  // the list reads the state's positions
    list_.build(state_, box_, reorder);
    if (reorder) recordsCurrent_ = false;  // a reorder permutes the state, not the records
  }
  // sampled steps (and builds without the packed kernel): the generic kernel on the state
  const bool packed = FastestKernel::kPacked && !sample;
  if (packed && !recordsCurrent_) packRecords();
  if (!packed) syncState();
  if (sample) sums_.resize(state_.size());
  const ForceParams fp{system_.damping, rate_};
  PairForceResult result;
  auto& b = pairBuffer_;
  const ForceOutput output = packed ? ForceOutput::Buffer : ForceOutput::State;
  if (system_.u > 0) {
    const SoftAttraction pot{system_.u};
    result = sample ? computePairForces<SoftAttraction, true>(pot, fp, state_, box_, list_, b,
                                                              &sums_, halfKick)
                    : computePairForces<SoftAttraction, false, FastestKernel>(
                          pot, fp, state_, box_, list_, b, nullptr, halfKick, packed, output);
  } else {
    const HarmonicRepulsion pot{};
    result = sample ? computePairForces<HarmonicRepulsion, true>(pot, fp, state_, box_, list_, b,
                                                                 &sums_, halfKick)
                    : computePairForces<HarmonicRepulsion, false, FastestKernel>(
                          pot, fp, state_, box_, list_, b, nullptr, halfKick, packed, output);
  }
  if (packed) {
    stateCurrent_ = false;
    kickPending_ = halfKick > 0.0;
  } else {
    recordsCurrent_ = false;
    kickPending_ = false;
  }
  if (result.brokenId >= 0 && overlapCheck_) {
    throw BlowUp(step_, result.brokenId, "overlap explosion (r/d_ij < 0.1); reduce integrator.dt");
  }
  if (result.nonFinite) checkFinite();
}

double Simulation::driftAndRemap() {
  if (!recordsCurrent_) packRecords();
  const std::size_t n = state_.size();
  const double dt = integrator_.dt, half = 0.5 * dt;
  box_.setStrain(box_.strain() + rate_ * dt);
  const double length = box_.length();
  const double offset = box_.wrappedOffset();
  const double jump = rate_ * length;
  auto& s = state_;
  double* __restrict records = pairBuffer_.records(n);
  const double* __restrict force = pairBuffer_.force.data();
  double* __restrict ux = s.unwrapX.data();
  double* __restrict uy = s.unwrapY.data();
  // displacement since the last list build, for the rebuild rule (no reference yet: rebuild)
  const bool measure = list_.referenceX() != nullptr && list_.referenceSize() == n;
  std::vector<double> noReference(measure ? 0 : n, 0.0);  // before the first build only
  const double* __restrict refX = measure ? list_.referenceX() : noReference.data();
  const double* __restrict refY = measure ? list_.referenceY() : noReference.data();
  const double strainSinceBuild = measure ? list_.strainSinceBuild(box_) : 0.0;
  const double invLength = 1.0 / length, jumpDt = jump * dt;
  double maxD2 = 0.0;
  int escaped = 0;
  const DriftArrays arrays{records, force, ux, uy, refX, refY};
  const DriftParams params{dt, half, length, offset, jump, invLength, jumpDt, strainSinceBuild};
  const bool pendingKick = kickPending_;
  const int threads = engineThreads(n);
  ThreadRanges& ranges = driftRanges_;
  ranges.prepare(n, threads);
  std::vector<ThreadResult>& results = pairBuffer_.results;
  results.assign(static_cast<std::size_t>(threads), ThreadResult{});
  teamOfThisThread().run(threads, [&](std::size_t t) {
    const std::size_t begin = ranges.begin(t), end = ranges.end(t);
    const double started = threads > 1 ? omp_get_wtime() : 0.0;
    ThreadResult& out = results[t];
    if (pendingKick) {
      driftRangeFastest<true>(arrays, params, begin, end, out.flag, out.value);
    } else {
      driftRangeFastest<false>(arrays, params, begin, end, out.flag, out.value);
    }
    if (threads > 1) ranges.time(t) = omp_get_wtime() - started;
  });
  if (threads > 1) ranges.rebalance();
  for (const ThreadResult& r : results) {
    escaped |= r.flag;
    maxD2 = std::max(maxD2, r.value);
  }
  kickPending_ = false;
  stateCurrent_ = false;
  if (!measure) maxD2 = std::numeric_limits<double>::infinity();
  if (escaped) {
    syncState();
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

void Simulation::checkFinite() {
  syncState();
  const std::size_t n = state_.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(state_.vx[i]) || !std::isfinite(state_.vy[i]) ||
        !std::isfinite(state_.x[i]) || !std::isfinite(state_.y[i])) {
      throw BlowUp(step_, state_.id[i], "non-finite position or velocity");
    }
  }
}

void Simulation::stepFast(bool sample) {
  const double maxDisplacement2 = driftAndRemap();
  ++step_;
  // forces, then the closing half kick (in the same pass on sampled steps; deferred to the next
  // drift otherwise)
  computeForces(sample, list_.needsRebuild(maxDisplacement2, box_), 0.5 * integrator_.dt);
}

void Simulation::step(bool sample) {
  stepFast(sample);
  syncState();
}

void Simulation::advance(long long steps) {
  for (long long k = 0; k < steps; ++k) stepFast(false);
  syncState();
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
