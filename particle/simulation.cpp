#include "particle/simulation.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "particle/drift.hpp"
#include "particle/thread_team.hpp"

namespace rheoband::particle {

namespace {
// Steps between spatial sorts of the particle arrays (with a list build). The force sums follow
// the memory order, so the sorts happen at fixed steps: a restarted run sorts where the
// uninterrupted one did.
constexpr long long kReorderSteps = 1000;

constexpr const char* kOverlapExplosion = "overlap explosion (r/d_ij < 0.1); reduce integrator.dt";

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
  const bool kick = kickPending_;
  // in parallel: on two threads most records are still in the cache of the core that drifted them
  forEachRange(engineThreads(n), n, [&](std::size_t, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      s.x[i] = records[4 * i];
      s.y[i] = records[4 * i + 1];
      s.vx[i] = records[4 * i + 2];
      s.vy[i] = records[4 * i + 3];
      s.fx[i] = force[2 * i];
      s.fy[i] = force[2 * i + 1];
      if (kick) {  // the closing kick the next drift would apply first
        s.vx[i] += halfKick * s.fx[i];
        s.vy[i] += halfKick * s.fy[i];
      }
    }
  });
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
  // the unwrapped y may have changed (a reorder, mutableState) since the records were current
  rebuildImageBits();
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
    displacementBound_ = 0.0;
    if (reorder) recordsCurrent_ = false;  // a reorder permutes the state, not the records
  }
  // sampled steps (and builds without the packed kernel): the generic kernel on the state
  const bool packed = !sample;
  if (packed && !recordsCurrent_) packRecords();
  if (!packed) syncState();
  if (sample) sums_.resize(state_.size());
  const ForceParams fp{system_.damping, rate_};
  PairForceResult result;
  auto& b = pairBuffer_;
  const ForceOutput output = packed ? ForceOutput::kBuffer : ForceOutput::kState;
  if (system_.u > 0) {
    const SoftAttraction pot{system_.u};
    result = sample ? computePairForces<SoftAttraction, true>(pot, fp, state_, box_, list_, b,
                                                              &sums_, halfKick)
                    : computePairForces<SoftAttraction, false, PackedKernel>(
                          pot, fp, state_, box_, list_, b, nullptr, halfKick, packed, output);
  } else {
    const HarmonicRepulsion pot{};
    result = sample ? computePairForces<HarmonicRepulsion, true>(pot, fp, state_, box_, list_, b,
                                                                 &sums_, halfKick)
                    : computePairForces<HarmonicRepulsion, false, PackedKernel>(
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
    throw BlowUp(step_, result.brokenId, kOverlapExplosion);
  }
  if (result.nonFinite) checkFinite();
}

DriftParams Simulation::advanceStrain(LeesEdwardsBox& box) const {
  const double dt = integrator_.dt;
  box.setStrain(box.strain() + rate_ * dt);
  const double length = box.length();
  const double jump = rate_ * length;
  return {dt, 0.5 * dt, length, box.wrappedOffset(), jump, 1.0 / length, jump * dt, rate_};
}

double Simulation::driftAndRemap() {
  if (!recordsCurrent_) packRecords();
  const std::size_t n = state_.size();
  auto& s = state_;
  const DriftArrays arrays{pairBuffer_.records(n), pairBuffer_.force.data(), s.unwrapX.data(),
                           s.unwrapY.data()};
  const DriftParams params = advanceStrain(box_);
  const bool pendingKick = kickPending_;
  const int threads = engineThreads(n);
  ThreadRanges& ranges = driftRanges_;
  ranges.prepare(n, threads);
  driftOut_.resize(static_cast<std::size_t>(threads));
  const std::uint64_t* bits = imageBits_.data();
  const SimdKernels& kernels = engineKernels();
  teamOfThisThread().run(threads, [&](std::size_t t) {
    const std::size_t begin = ranges.begin(t), end = ranges.end(t);
    const double started = threads > 1 ? omp_get_wtime() : 0.0;
    driftOut_[t].clear();
    driftRange(kernels, pendingKick, arrays, bits, params, begin, end, driftOut_[t]);
    if (threads > 1) ranges.time(t) = omp_get_wtime() - started;
  });
  if (threads > 1) ranges.rebalance();
  kickPending_ = false;
  stateCurrent_ = false;
  const DriftSummary summary = summarizeDrift(params.invLength, true);
  if (summary.escaped) throwEscape();
  return summary.maxPeculiar2;
}

Simulation::DriftSummary Simulation::summarizeDrift(double invLength, bool applyEvents) {
  DriftSummary summary{false, 0.0};
  for (const DriftOutput& out : driftOut_) {
    summary.escaped = summary.escaped || out.escaped != 0;
    summary.maxPeculiar2 = std::max(summary.maxPeculiar2, out.maxPeculiar2);
    if (!applyEvents) continue;
    for (std::size_t k = 0; k < out.eventCount; ++k) {
      const DriftEvent& e = out.events[k];
      const auto i = static_cast<std::size_t>(e.index);
      setImageBit(i, awayFromCell(state_.unwrapY[i], invLength));
    }
  }
  return summary;
}

void Simulation::throwEscape() {
  syncState();
  const auto& s = state_;
  const double dt = integrator_.dt, length = box_.length();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!std::isfinite(s.vx[i]) || !std::isfinite(s.vy[i]) ||
        std::max(std::abs(s.vx[i]), std::abs(s.vy[i])) * dt >= 0.5 * length) {
      throw BlowUp(step_ + 1, s.id[i], "a particle moved more than half a box length in one step");
    }
  }
  throw BlowUp(step_ + 1, -1, "a particle left the cell");
}

void Simulation::setImageBit(std::size_t i, bool away) {
  const std::uint64_t bit = std::uint64_t{1} << (i % 64);
  imageBits_[i / 64] = away ? (imageBits_[i / 64] | bit) : (imageBits_[i / 64] & ~bit);
}

void Simulation::rebuildImageBits() {
  const std::size_t n = state_.size();
  imageBits_.assign(n / 64 + 1, 0);
  const double invLength = 1.0 / box_.length();
  for (std::size_t i = 0; i < n; ++i) setImageBit(i, awayFromCell(state_.unwrapY[i], invLength));
}

double Simulation::grownBound(double bound, double maxPeculiar2) const {
  return bound + integrator_.dt * (std::sqrt(maxPeculiar2) + std::abs(rate_) * bound);
}

bool Simulation::listNeedsRebuild(double maxPeculiar2) {
  // Per step every particle's D grows by at most dt (|w| + |rate| |D_y|), w its peculiar
  // velocity at the half step (neighbor_list.hpp): a bound on max|D| that costs no memory
  // traffic. Only when the bound would rebuild is D itself measured.
  const double bound = grownBound(displacementBound_, maxPeculiar2);
  // (an unknown bound, infinite, or a NaN velocity: measure; NaN compares false in the rule)
  if (std::isfinite(bound)) {
    displacementBound_ = bound;
    if (!list_.needsRebuild(bound * bound, box_)) return false;
  }
  const double measured2 = maxDisplacement2();
  if (list_.needsRebuild(measured2, box_)) return true;
  displacementBound_ = std::sqrt(measured2);
  return false;
}

double Simulation::maxDisplacement2() const {
  // (inside advance() the positions are in the records)
  if (recordsCurrent_ && !stateCurrent_) {
    const double* records = pairBuffer_.records();
    return list_.maxDisplacement2(
        state_, box_, [&](std::size_t i) { return records[4 * i]; },
        [&](std::size_t i) { return records[4 * i + 1]; });
  }
  return list_.maxDisplacement2(
      state_, box_, [&](std::size_t i) { return state_.x[i]; },
      [&](std::size_t i) { return state_.y[i]; });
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
  const double maxPeculiar2 = driftAndRemap();
  ++step_;
  // forces, then the closing half kick (in the same pass on sampled steps; deferred to the next
  // drift otherwise)
  computeForces(sample, listNeedsRebuild(maxPeculiar2), 0.5 * integrator_.dt);
}

void Simulation::step(bool sample) {
  stepFast(sample);
  syncState();
}

void Simulation::advance(long long steps) {
  long long k = 0;
  while (k < steps) {
    // the steps before the next reorder (a step whose index is a multiple of kReorderSteps)
    const long long clear = kReorderSteps - 1 - step_ % kReorderSteps;
    if (!(recordsCurrent_ && clear > 0)) {
      stepFast(false);
      ++k;
      continue;
    }
    const long long most = std::min(steps - k, clear);
    const TeamSteps taken = system_.u > 0 ? teamSteps(SoftAttraction{system_.u}, most)
                                          : teamSteps(HarmonicRepulsion{}, most);
    k += taken.steps;
    if (taken.stop == TeamStop::kCheck) {  // the rest of a step whose drift the team made
      ++step_;
      computeForces(false, listNeedsRebuild(taken.maxPeculiar2), 0.5 * integrator_.dt);
      ++k;
    }
  }
  syncState();
}

template <class Potential>
Simulation::TeamSteps Simulation::teamSteps(const Potential& potential, long long maxSteps) {
  const double dt = integrator_.dt, half = 0.5 * dt;
  const ForceParams fp{system_.damping, rate_};
  PairForcePass<Potential, false, PackedKernel> shared(potential, fp, state_, box_, list_,
                                                        pairBuffer_, nullptr, half, true,
                                                        ForceOutput::kBuffer);
  shared.prepare();
  const std::size_t nt = shared.threads();
  driftOut_.resize(nt);
  std::vector<ThreadResult> busy(nt);  // per thread: seconds of work per step
  ThreadRanges& ranges = pairBuffer_.ranges;
  auto& s = state_;
  const DriftArrays arrays{const_cast<double*>(std::as_const(pairBuffer_).records()),
                           pairBuffer_.force.data(), s.unwrapX.data(), s.unwrapY.data()};
  const std::uint64_t* bits = imageBits_.data();
  const SimdKernels& kernels = engineKernels();
  const LeesEdwardsBox startBox = box_;
  const double startBound = displacementBound_;
  const bool startKick = kickPending_;
  TeamSteps result{0, TeamStop::kDone, 0.0};
  ThreadTeam& team = teamOfThisThread();
  // Every thread takes the same decisions from the same data (read after a barrier) and keeps
  // the same copies of the box and the bound; thread 0's are kept at the end.
  team.run(static_cast<int>(nt), [&](std::size_t t) {
    PairForcePass<Potential, false, PackedKernel> pass = shared;
    LeesEdwardsBox box = startBox;
    double bound = startBound;
    bool pendingKick = startKick;
    double seconds = 0.0, maxPeculiar2 = 0.0;
    long long done = 0;
    TeamStop stop = TeamStop::kDone;
    const std::size_t begin = ranges.begin(t), end = ranges.end(t);
    while (done < maxSteps) {
      // the drift of driftAndRemap, on the force pass's ranges
      const double started = nt > 1 ? omp_get_wtime() : 0.0;
      const DriftParams params = advanceStrain(box);
      driftOut_[t].clear();
      driftRange(kernels, pendingKick, arrays, bits, params, begin, end, driftOut_[t]);
      pendingKick = false;
      if (nt > 1) seconds += omp_get_wtime() - started;
      team.barrier();
      // (thread 0 updates the image bits: the next drift reads them after the pass's barrier)
      const DriftSummary summary = summarizeDrift(params.invLength, t == 0);
      maxPeculiar2 = summary.maxPeculiar2;
      if (summary.escaped) {
        stop = TeamStop::kEscape;
        break;
      }
      // listNeedsRebuild's bound; where it would rebuild, the caller measures
      const double next = grownBound(bound, maxPeculiar2);
      if (!std::isfinite(next) || list_.needsRebuild(next * next, box)) {
        stop = TeamStop::kCheck;
        break;
      }
      bound = next;
      pass.setBox(box);
      pass.run(t);
      if (nt > 1) seconds += ranges.time(t);
      pendingKick = true;
      ++done;
      if (overlapCheck_ && pass.minSeparation() < pass.kBlowUpOverlap) {
        stop = TeamStop::kOverlap;
        break;
      }
    }
    busy[t].value = done > 0 ? seconds / static_cast<double>(done) : 0.0;
    if (t == 0) {
      result = {done, stop, maxPeculiar2};
      box_ = box;
      displacementBound_ = bound;
    }
  });
  step_ += result.steps;
  stateCurrent_ = false;
  // after a force pass the closing kick waits for the next drift; after a drift, none does
  kickPending_ = result.stop == TeamStop::kCheck || result.stop == TeamStop::kEscape
                     ? false
                     : (result.steps > 0 || kickPending_);
  if (nt > 1 && result.steps > 0) {
    for (std::size_t t = 0; t < nt; ++t) ranges.time(t) = busy[t].value;
    ranges.rebalance();
  }
  if (result.stop == TeamStop::kEscape) throwEscape();
  if (result.stop == TeamStop::kOverlap) {
    shared.setBox(box_);
    const PairForceResult broken = shared.finish(false);
    throw BlowUp(step_, broken.brokenId, kOverlapExplosion);
  }
  return result;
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
