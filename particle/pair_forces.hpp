#pragma once
// The one pair loop of the engine: conservative force of a potential functor, the overlap
// damping of eq. (2), and (only when asked) the per-particle virial, energy and contact counts.
// The Lees-Edwards minimum image comes from LeesEdwardsBox; across the y boundary the image of j
// moves with the velocity jump rate * L, which enters the damping.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>
#include <utility>
#include <vector>

#include "particle/box.hpp"
#include "particle/neighbor_list.hpp"
#include "particle/potential.hpp"
#include "particle/simd_kernels.hpp"
#include "particle/state.hpp"
#include "particle/thread_team.hpp"

namespace rheoband::particle {

// The sampled terms of one pair: its virial r_ij,a F_ij,b, energy V(r_ij) and contact kind.
struct PairTerms {
  double wxx = 0.0, wxy = 0.0, wyx = 0.0, wyy = 0.0, energy = 0.0, repulsive = 0.0,
         attractive = 0.0;
  // each pair counts half on each of its particles (r_ij F_ij is the same from both sides)
  void addHalf(const PairTerms& t) {
    wxx += 0.5 * t.wxx;
    wxy += 0.5 * t.wxy;
    wyx += 0.5 * t.wyx;
    wyy += 0.5 * t.wyy;
    energy += 0.5 * t.energy;
    repulsive += 0.5 * t.repulsive;
    attractive += 0.5 * t.attractive;
  }
};

// Per-particle pair sums of one force evaluation; each pair counted half on each particle.
struct PairSums {
  std::vector<double> virialXX, virialXY, virialYX, virialYY;  // sum 1/2 r_ij,a F_ij,b
  std::vector<double> energy;                                  // sum 1/2 V(r_ij)
  std::vector<double> repulsive, attractive;                   // 1/2 per contact
  void resize(std::size_t n) {
    for (auto* a : {&virialXX, &virialXY, &virialYX, &virialYY, &energy, &repulsive, &attractive}) {
      a->assign(n, 0.0);
    }
  }
  PairTerms at(std::size_t i) const {
    return {virialXX[i], virialXY[i],  virialYX[i],  virialYY[i],
            energy[i],   repulsive[i], attractive[i]};
  }
  void set(std::size_t i, const PairTerms& t) {
    virialXX[i] = t.wxx;
    virialXY[i] = t.wxy;
    virialYX[i] = t.wyx;
    virialYY[i] = t.wyy;
    energy[i] = t.energy;
    repulsive[i] = t.repulsive;
    attractive[i] = t.attractive;
  }
  void addHalf(std::size_t i, const PairTerms& t) {
    PairTerms sum = at(i);
    sum.addHalf(t);
    set(i, sum);
  }
};

struct ForceParams {
  double damping;  // b
  double rate;     // imposed shear rate, for the image velocity across the y boundary
};

// (x, y) in one register: the per-particle sums add both components in one instruction (the
// same IEEE operation on each lane as two scalar additions).
typedef double Vec2 __attribute__((vector_size(16), aligned(8), may_alias));
typedef long long Mask2 __attribute__((vector_size(16)));
inline Vec2 load2(const double* p) {
  return *reinterpret_cast<const Vec2*>(p);
}
inline void store2(double* p, Vec2 v) {
  *reinterpret_cast<Vec2*>(p) = v;
}

// Per-pair results of a chunk of the half list, one per thread: the force on the pair's first
// particle, and the virial, energy and contact terms on sampled steps only. Also the thread's
// halo: pairs whose second particle belongs to a later thread, added by that thread afterwards.
struct PairChunk {
  std::vector<double> force;  // (fx, fy) of pair q at 2 q, 2 q + 1 (packed kernel: near pair q)
  std::vector<double> wxx, wxy, wyx, wyy, energy, repulsive, attractive;
  // packed kernel: the chunk's pairs inside the cutoff (list index, separation, relative
  // velocity, d_ij), with 8 spare slots for whole-vector stores
  std::vector<std::int32_t> nearFirst, nearSecond, nearPair;
  std::vector<double> nearDx, nearDy, nearDvx, nearDvy, nearD;
  void reserveNear(std::size_t pairs) {
    if (force.size() < 2 * (pairs + 8)) force.resize(2 * (pairs + 8));
    if (nearPair.size() >= pairs + 8) return;
    for (auto* a : {&nearFirst, &nearSecond, &nearPair}) a->resize(pairs + 8);
    for (auto* a : {&nearDx, &nearDy, &nearDvx, &nearDvy, &nearD}) a->resize(pairs + 8);
  }
  NearPairs near() {
    return {nearFirst.data(), nearSecond.data(), nearPair.data(), nearDx.data(),
            nearDy.data(),    nearDvx.data(),    nearDvy.data(),   
            nearD.data()};
  }
  PairTerms terms(std::size_t q) const {
    return {wxx[q], wxy[q], wyx[q], wyy[q], energy[q], repulsive[q], attractive[q]};
  }
  void reserve(std::size_t pairs, bool sample) {
    if (force.size() < 2 * pairs) force.resize(2 * pairs);
    if (sample && wxx.size() < pairs) {
      for (auto* a : {&wxx, &wxy, &wyx, &wyy, &energy, &repulsive, &attractive}) a->resize(pairs);
    }
  }
};
struct HaloPair {  // 24 bytes: the other thread reads these every step
  std::int32_t second;
  double fx, fy;
};
// The particle ranges of the threads in the force pass and the drift. The sums do not depend on
// them (see computePairForces), so they need not be equal: after each pass they move towards
// equal times, because cores are not equally fast. On this 2-vCPU machine one core computes the
// same range up to 1.5x slower than the other while both are busy.
struct ThreadRanges {
  std::vector<std::size_t> bounds;  // thread t owns particles [bounds[t], bounds[t + 1])
  std::vector<double> seconds;      // per thread: its time for its range in the last pass
  std::vector<double> speeds;       // per thread: particles per second, smoothed over passes
  bool adaptive = true;             // false: keep the bounds as set (tests)
  // Equal ranges when the particle or thread count changed.
  void prepare(std::size_t n, int threads) {
    const auto count = static_cast<std::size_t>(threads);
    if (bounds.size() == count + 1 && bounds.back() == n) return;
    bounds.resize(count + 1);
    for (std::size_t t = 0; t <= count; ++t) bounds[t] = n * t / count;
    seconds.assign(kStride * count, 0.0);
    speeds.assign(count, 0.0);
  }
  std::size_t begin(std::size_t t) const { return bounds[t]; }
  std::size_t end(std::size_t t) const { return bounds[t + 1]; }
  double& time(std::size_t t) { return seconds[kStride * t]; }  // one cache line per thread
  // The ranges that the smoothed speeds make equal in time, in multiples of 8 particles; every
  // thread keeps at least a quarter of an equal share. The speeds are averaged over the last
  // ~8 passes: one pass's time jitters (interrupts, the other core's load) by more than the
  // imbalance it would correct, and following it made the threads wait for each other.
  void rebalance() {
    const std::size_t count = bounds.size() - 1, n = bounds.back();
    if (!adaptive || count < 2) return;
    constexpr double kWeight = 0.125;
    double total = 0.0;
    for (std::size_t t = 0; t < count; ++t) {
      if (!(time(t) > 0.0)) return;
      const double measured = static_cast<double>(end(t) - begin(t)) / time(t);
      speeds[t] = speeds[t] > 0.0 ? speeds[t] + kWeight * (measured - speeds[t]) : measured;
      total += speeds[t];
    }
    const double minimumShare = 0.25 * static_cast<double>(n) / static_cast<double>(count);
    double edge = 0.0;
    for (std::size_t t = 0; t + 1 < count; ++t) {
      edge += std::max(minimumShare, static_cast<double>(n) * speeds[t] / total);
      const auto rounded = static_cast<std::size_t>(edge / 8.0 + 0.5) * 8;
      const std::size_t low = bounds[t] + 1, high = n - (count - 1 - t);
      bounds[t + 1] = std::clamp(rounded, std::min(low, high), high);
      edge = static_cast<double>(bounds[t + 1]);
    }
  }

 private:
  static constexpr std::size_t kStride = 8;
};

struct PairBuffer {
  ThreadRanges ranges;
  std::vector<ThreadResult> results;        // per thread, of the last pass
  std::vector<PairChunk> chunk;             // per thread
  std::vector<std::vector<HaloPair>> halo;  // per thread, in the order the pairs were summed
  std::vector<std::vector<PairTerms>> haloTerms;  // beside halo, on sampled steps only
  std::vector<double> force;                // (fx, fy) of particle i at 2 i, 2 i + 1
  std::vector<double> recordStore;          // (x, y, vx, vy) per particle, 32-byte aligned
  double* records(std::size_t n) {
    recordStore.resize(4 * n + 4);
    return const_cast<double*>(static_cast<const PairBuffer*>(this)->records());
  }
  const double* records() const {  // as last sized
    const auto address = reinterpret_cast<std::uintptr_t>(recordStore.data());
    return recordStore.data() + ((32 - address % 32) % 32) / sizeof(double);
  }
};

// Which pair kernel computes the unsampled steps: the generic loop, or the packed-record
// kernel of the engine's SIMD path (simd_kernels.hpp: near pairs selected from the records, then
// their forces). Same bits either way; sampled steps always take the generic loop.
struct GenericKernel {
  static constexpr bool kPacked = false;
};
struct PackedKernel {
  static constexpr bool kPacked = true;
};

struct PairKernelInput {
  const double *x, *y, *vx, *vy;
  const std::int32_t *first, *second;
  const double* pairDiameter;  // d_ij per pair
  const std::uint8_t* pairCode;  // or null: d_ij = codeDiameter[pairCode[p]] (two sizes)
  const double* codeDiameter;
  LeesEdwardsBox box;
  double cutoffFactor;  // pair cutoff in units of d_ij
  double damping;       // b
  double jump;          // velocity of the image one period up: rate * L
};

// Pairs [begin, end) of the half list into out[p - begin]; returns the smallest r / d_ij seen.
// A flat loop with gathers, no data-dependent branches (a pair beyond the cutoff contributes
// an exact zero) and only local copies of the parameters, so that it vectorizes.
template <class Potential, bool kSample>
double pairKernel(const Potential& potential, const PairKernelInput& in, std::size_t begin,
                  std::size_t end, PairChunk& out) {
  const double* __restrict px = in.x;
  const double* __restrict py = in.y;
  const double* __restrict pvx = in.vx;
  const double* __restrict pvy = in.vy;
  const double* __restrict pairD = in.pairDiameter + begin;
  const std::int32_t* __restrict first = in.first + begin;
  const std::int32_t* __restrict second = in.second + begin;
  double* __restrict bf = out.force.data();
  const LeesEdwardsBox box = in.box;
  const Potential pot = potential;
  const double cut = in.cutoffFactor, b = in.damping, jump = in.jump;
  const std::size_t count = end - begin;
  double minX = 1.0;
#pragma omp simd reduction(min : minX)
  for (std::size_t p = 0; p < count; ++p) {
    const std::int32_t i = first[p], j = second[p];
    const auto mi = box.minimumImage(px[i] - px[j], py[i] - py[j]);
    const double r2 = mi.dx * mi.dx + mi.dy * mi.dy;
    const double dij = pairD[p];
    const double rc = cut * dij;
    const bool inside = r2 < rc * rc;
    const double r = std::sqrt(r2);
    const double invRD = 1.0 / (r * dij);  // one division for both 1/r and 1/d_ij
    const double invR = invRD * dij;
    const double invD = invRD * r;
    const double x = r * invD;
    const bool overlap = x < 1.0;
    const double dvx = pvx[i] - pvx[j] - mi.imageY * jump;
    const double dvy = pvy[i] - pvy[j];
    const double damping = overlap ? b * (dvx * mi.dx + dvy * mi.dy) * invR : 0.0;
    const double fOverR = inside ? (pot.force(x, invD) - damping) * invR : 0.0;
    minX = std::min(minX, x);
    const double fx = fOverR * mi.dx, fy = fOverR * mi.dy;
    bf[2 * p] = fx;
    bf[2 * p + 1] = fy;
    if constexpr (kSample) {
      out.wxx[p] = mi.dx * fx;
      out.wxy[p] = mi.dx * fy;
      out.wyx[p] = mi.dy * fx;
      out.wyy[p] = mi.dy * fy;
      out.energy[p] = inside ? pot.energy(x) : 0.0;
      const bool repulsive = overlap || x == 1.0;
      out.repulsive[p] = inside && repulsive ? 1.0 : 0.0;
      out.attractive[p] = inside && !repulsive ? 1.0 : 0.0;
    }
  }
  return minX;
}

struct PairForceResult {
  long long brokenId = -1;  // a particle whose overlap passed the blow-up threshold
  bool nonFinite = false;   // a velocity became NaN or infinite in the closing half kick
};

// Where computePairForces leaves the forces: in the state (s.fx, s.fy, with the closing half
// kick applied to s.vx, s.vy when halfKick > 0), or only in buffer.force (packed kernel: the
// integrator reads them from there and applies the kick itself; the state is left untouched).
enum class ForceOutput { kState, kBuffer };

// Forces (and, with kSample, the pair sums) for the current positions; with halfKick > 0 and
// ForceOutput::kState also the closing half kick v += halfKick f of velocity Verlet, fused to
// save a pass. recordsCurrent: buffer.records() already holds the current (x, y, vx, vy)
// (packed kernel; required with ForceOutput::kBuffer, which does not read the state's arrays).
//
// The order of the sums is that of one thread walking the half list backwards: particle k adds
// the pairs it is first of (partners in decreasing index), then those it is second of (partners
// in decreasing index), i.e. all its partners in decreasing memory index. With T threads, each
// owns a range of particles and walks the pairs they are first of backwards, in chunks: the
// pair forces of a chunk come from the vectorized pairKernel into an L1 buffer, then are added
// to both particles. A pair whose second particle belongs to a later thread (its partner index
// is lower than all of that thread's own) goes to a halo list, which the owner adds after its
// own pairs, from the nearest thread down: exactly the one-thread order. The force of a pair on
// its second particle is exactly minus that on its first (every term flips sign exactly under
// i <-> j), and a pair beyond the cutoff adds an exact zero, so the sums do not depend on the
// thread count or on which pairs the list holds.
// One evaluation of the pair forces, in three parts: prepare() on the caller (sizes the
// buffers), run(t) on each thread t of the caller's team (with the pass's barriers), finish() on
// the caller (the blow-up check and the rebalance of the ranges). computePairForces runs the
// three; the integrator's team loop (Simulation::advance) runs run(t) inside its own team run,
// a pass per step.
template <class Potential, bool kSample, class Kernel = GenericKernel>
class PairForcePass {
 public:
  PairForcePass(const Potential& potential, const ForceParams& fp, ParticleState& s,
                const LeesEdwardsBox& box, const NeighborList& list, PairBuffer& buffer,
                PairSums* sums, double halfKick, bool recordsCurrent, ForceOutput output)
      : potential_(potential),
        fp_(fp),
        s_(s),
        box_(box),
        list_(list),
        buffer_(buffer),
        sums_(sums),
        halfKick_(halfKick),
        recordsCurrent_(recordsCurrent),
        output_(output),
        threads_(static_cast<std::size_t>(engineThreads(s.size()))),
        kernels_(&engineKernels()) {}

  void setBox(const LeesEdwardsBox& box) { box_ = box; }
  std::size_t threads() const { return threads_; }

  void prepare() {
    const std::size_t n = s_.size();
    buffer_.chunk.resize(threads_);
    buffer_.halo.resize(threads_);
    buffer_.haloTerms.resize(threads_);
    buffer_.force.resize(2 * n);
    if (kPacked) buffer_.records(n);
    buffer_.ranges.prepare(n, static_cast<int>(threads_));
    buffer_.results.assign(threads_, ThreadResult{0, 1.0});
    team_ = &teamOfThisThread();
  }

  // The smallest r / d_ij of the pass (every thread's is final once the pass's halo barrier is
  // passed).
  double minSeparation() const {
    double minX = 1.0;
    for (std::size_t t = 0; t < threads_; ++t) minX = std::min(minX, buffer_.results[t].value);
    return minX;
  }

  static constexpr double kBlowUpOverlap = 0.1;  // r / d_ij below which the run is declared broken

  void run(std::size_t t) const {
    constexpr std::size_t kChunkParticles = 256;  // a chunk's pair results stay in L1
    const Potential& potential = potential_;
    [[maybe_unused]] const ForceParams& fp = fp_;
    ParticleState& s = s_;
    const NeighborList& list = list_;
    PairBuffer& buffer = buffer_;
    PairSums* sums = sums_;
    const double halfKick = halfKick_;
    const bool recordsCurrent = recordsCurrent_;
    const ForceOutput output = output_;
    const std::size_t nt = threads_;
    [[maybe_unused]] const std::size_t pairs = list.pairCount();
    const PairKernelInput in = input();
    [[maybe_unused]] const NearPairInput nearInput = {
        kPacked ? std::as_const(buffer).records() : nullptr,
        in.first, in.second, in.pairDiameter, in.pairCode, in.codeDiameter, pairs, in.box,
        in.cutoffFactor, in.jump};
    double* forceData = buffer.force.data();
    double* records = kPacked ? const_cast<double*>(std::as_const(buffer).records()) : nullptr;
    ThreadRanges& ranges = buffer.ranges;
    ThreadTeam& team = *team_;
    buffer.results[t] = ThreadResult{0, 1.0};
    double& minXOut = buffer.results[t].value;
    bool nonFiniteOut = false;
    double* __restrict force = forceData;
    const std::int32_t* __restrict second = list.pairSecond();
    const std::size_t begin = ranges.begin(t), end = ranges.end(t);
    const double started = nt > 1 ? omp_get_wtime() : 0.0;
    if (kPacked && !recordsCurrent) {  // (recordsCurrent: the integrator keeps them)
      for (std::size_t i = begin; i < end; ++i) {
        records[4 * i] = s.x[i];
        records[4 * i + 1] = s.y[i];
        records[4 * i + 2] = s.vx[i];
        records[4 * i + 3] = s.vy[i];
      }
      team.barrier();
    }
    PairChunk& out = buffer.chunk[t];
    std::vector<HaloPair>& halo = buffer.halo[t];
    std::vector<PairTerms>& haloTerms = buffer.haloTerms[t];
    halo.clear();
    haloTerms.clear();
    for (std::size_t i1 = end; i1 > begin;) {
      const std::size_t i0 = i1 - std::min(kChunkParticles, i1 - begin);
      const std::size_t p0 = list.pairStart(i0), p1 = list.pairStart(i1);
      out.reserve(p1 - p0, kSample);
      const std::size_t* __restrict start = list.pairStarts();
      if constexpr (kPacked) {
        // only the pairs inside the cutoff are computed and added: the others add exact zeros.
        // Nothing has been added to the chunk's particles yet (their partners of higher index
        // added to themselves; those of lower index come later), so they start from zero, and
        // the near pairs, in decreasing list order, give every particle the one-thread order.
        out.reserveNear(p1 - p0);
        const NearPairs nearPairs = out.near();
        double* chunkForce = out.force.data();
        std::size_t near = 0;
        if constexpr (std::is_same_v<Potential, SoftAttraction>) {
          near = kernels_->attractivePairs(potential.u, fp.damping, nearInput, p0, p1, nearPairs,
                                           chunkForce, minXOut);
        } else {
          static_assert(std::is_same_v<Potential, HarmonicRepulsion>);
          near = kernels_->repulsivePairs(fp.damping, nearInput, p0, p1, nearPairs, chunkForce,
                                          minXOut);
        }
        std::fill(force + 2 * i0, force + 2 * i1, 0.0);
        const double* __restrict nearForce = chunkForce;
        const std::int32_t* __restrict nearFirst = out.nearFirst.data();
        const std::int32_t* __restrict nearSecond = out.nearSecond.data();
        // The pairs of a particle as first are consecutive here and nothing else adds to it
        // meanwhile, so its sum runs in a register (0 + f1 + f2 ..., the order of the walk) and
        // is stored after every pair: no read-modify-write of memory chains pair to pair.
        std::size_t current = end;  // no particle yet
        Vec2 own = {0.0, 0.0};
        for (std::size_t c = 0; c < near; ++c) {
          const Vec2 f = load2(nearForce + 2 * c);
          const auto i = static_cast<std::size_t>(nearFirst[c]);
          const auto j = static_cast<std::size_t>(nearSecond[c]);
          // (own & mask): no branch, whose outcome (a particle's second near pair or not) is
          // random; the mask keeps own or gives +0.0, as the sum's start
          const long long keep = -static_cast<long long>(i == current);
          own = reinterpret_cast<Vec2>(reinterpret_cast<Mask2>(own) & Mask2{keep, keep}) + f;
          current = i;
          store2(force + 2 * i, own);
          if (j < end) {
            store2(force + 2 * j, load2(force + 2 * j) - f);
          } else {
            halo.push_back({nearSecond[c], f[0], f[1]});
          }
        }
      } else {
        minXOut = std::min(minXOut, pairKernel<Potential, kSample>(potential, in, p0, p1, out));
        const double* __restrict chunkForce = out.force.data();
        for (std::size_t i = i1; i-- > i0;) {
          Vec2 a = {0.0, 0.0};
          PairTerms own;
          for (std::size_t p = start[i + 1]; p-- > start[i];) {
            const std::size_t q = p - p0;
            const Vec2 f = load2(chunkForce + 2 * q);
            a += f;
            const auto j = static_cast<std::size_t>(second[p]);
            PairTerms terms;
            if constexpr (kSample) {
              terms = out.terms(q);
              own.addHalf(terms);
            }
            if (j < end) {
              store2(force + 2 * j, load2(force + 2 * j) - f);
              if constexpr (kSample) sums->addHalf(j, terms);
            } else {
              halo.push_back({second[p], f[0], f[1]});
              if constexpr (kSample) haloTerms.push_back(terms);
            }
          }
          // nothing has been added to i yet: its partners of lower index come later
          store2(force + 2 * i, a);
          if constexpr (kSample) sums->set(i, own);
        }
      }
      i1 = i0;
    }
    if (nt > 1) ranges.time(t) = omp_get_wtime() - started;
    team.barrier();
    // the halos of the earlier threads, nearest first: their pairs have lower first indices
    for (std::size_t u = t; u-- > 0;) {
      const std::vector<HaloPair>& from = buffer.halo[u];
      for (std::size_t k = 0; k < from.size(); ++k) {
        const HaloPair& h = from[k];
        const auto j = static_cast<std::size_t>(h.second);
        if (j < begin || j >= end) continue;
        force[2 * j] -= h.fx;
        force[2 * j + 1] -= h.fy;
        if constexpr (kSample) sums->addHalf(j, buffer.haloTerms[u][k]);
      }
    }
    double* __restrict fx = s.fx.data();
    double* __restrict fy = s.fy.data();
    if (output == ForceOutput::kBuffer) {
      // the integrator reads buffer.force
    } else if (halfKick > 0.0) {
      double* __restrict vx = s.vx.data();
      double* __restrict vy = s.vy.data();
      // 0 * v is NaN for an infinite or NaN v: one sum flags them all and the loop vectorizes
      double poison = 0.0;
#pragma omp simd reduction(+ : poison)
      for (std::size_t i = begin; i < end; ++i) {
        fx[i] = force[2 * i];
        fy[i] = force[2 * i + 1];
        vx[i] += halfKick * fx[i];
        vy[i] += halfKick * fy[i];
        poison += 0.0 * vx[i] + 0.0 * vy[i];
      }
      nonFiniteOut = nonFiniteOut || !(poison == 0.0);
    } else {
      for (std::size_t i = begin; i < end; ++i) {
        fx[i] = force[2 * i];
        fy[i] = force[2 * i + 1];
      }
    }
    buffer.results[t].flag = nonFiniteOut ? 1 : 0;
  }

  PairForceResult finish(bool rebalance) {
    const std::size_t pairs = list_.pairCount();
    const ParticleState& s = s_;
    const double* records = kPacked ? std::as_const(buffer_).records() : nullptr;
    bool nonFinite = false;
    for (const ThreadResult& r : buffer_.results) nonFinite = nonFinite || r.flag != 0;
    const double minX = minSeparation();
    if (rebalance && threads_ > 1) buffer_.ranges.rebalance();
    const LeesEdwardsBox& box = box_;
    const NeighborList& list = list_;
    PairForceResult result;
    result.nonFinite = nonFinite;
    if (minX >= kBlowUpOverlap) return result;
    // rare: name the lowest id among the particles of the offending pairs (the positions are in
    // the records when the state was not read)
    const bool fromRecords = kPacked;
    auto px = [&](std::size_t i) { return fromRecords ? records[4 * i] : s.x[i]; };
    auto py = [&](std::size_t i) { return fromRecords ? records[4 * i + 1] : s.y[i]; };
    for (std::size_t p = 0; p < pairs; ++p) {
      const auto i = static_cast<std::size_t>(list.pairFirst()[p]);
      const auto j = static_cast<std::size_t>(list.pairSecond()[p]);
      const auto mi = box.minimumImage(px(i) - px(j), py(i) - py(j));
      const double x =
          std::sqrt(mi.dx * mi.dx + mi.dy * mi.dy) / (0.5 * (s.diameter[i] + s.diameter[j]));
      if (x < kBlowUpOverlap) {
        const long long id = std::min(s.id[i], s.id[j]);
        result.brokenId = result.brokenId < 0 ? id : std::min(result.brokenId, id);
      }
    }
    return result;
  }

 private:
  static constexpr bool kPacked = Kernel::kPacked && !kSample;
  PairKernelInput input() const {
    return {s_.x.data(),
            s_.y.data(),
            s_.vx.data(),
            s_.vy.data(),
            list_.pairFirst(),
            list_.pairSecond(),
            list_.pairDiameter(),
            list_.pairCode(),
            list_.pairCodeDiameters(),
            box_,
            potential_.cutoff(),
            fp_.damping,
            fp_.rate * box_.length()};
  }
  Potential potential_;
  ForceParams fp_;
  ParticleState& s_;
  LeesEdwardsBox box_;
  const NeighborList& list_;
  PairBuffer& buffer_;
  PairSums* sums_;
  double halfKick_;
  bool recordsCurrent_;
  ForceOutput output_;
  std::size_t threads_;
  const SimdKernels* kernels_;  // the engine's SIMD path, for the packed kernel
  ThreadTeam* team_ = nullptr;  // the caller's, set by prepare()
};

template <class Potential, bool kSample, class Kernel = GenericKernel>
PairForceResult computePairForces(const Potential& potential, const ForceParams& fp,
                                  ParticleState& s, const LeesEdwardsBox& box,
                                  const NeighborList& list, PairBuffer& buffer, PairSums* sums,
                                  double halfKick = 0.0, bool recordsCurrent = false,
                                  ForceOutput output = ForceOutput::kState) {
  PairForcePass<Potential, kSample, Kernel> pass(potential, fp, s, box, list, buffer, sums,
                                                 halfKick, recordsCurrent, output);
  pass.prepare();
  const auto threads = static_cast<int>(pass.threads());
  teamOfThisThread().run(threads, [&](std::size_t t) { pass.run(t); });
  return pass.finish(true);
}

}  // namespace rheoband::particle
