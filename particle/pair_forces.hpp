#pragma once
// The one pair loop of the engine: conservative force of a potential functor, the overlap
// damping of eq. (2), and (only when asked) the per-particle virial, energy and contact counts.
// The Lees-Edwards minimum image comes from LeesEdwardsBox; across the y boundary the image of j
// moves with the velocity jump rate * L, which enters the damping.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <omp.h>

#include "particle/box.hpp"
#include "particle/neighbor_list.hpp"
#include "particle/potential.hpp"
#include "particle/state.hpp"

namespace rheoband::particle {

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
};

struct ForceParams {
  double damping;    // b
  double rate;       // imposed shear rate, for the image velocity across the y boundary
};

// Per-pair results of one force evaluation (index = pair of the half list). The forces are the
// force on the pair's first particle; the virial and energy terms only on sampled steps.
struct PairBuffer {
  std::vector<double> fx, fy;
  std::vector<double> wxx, wxy, wyx, wyy, energy, repulsive, attractive;
  // one more than the pairs: the last is the zero-force padding pair of the incidence rows
  void resize(std::size_t pairs, bool sample) {
    fx.resize(pairs + 1);
    fy.resize(pairs + 1);
    fx[pairs] = fy[pairs] = 0.0;
    if (sample) {
      for (auto* a : {&wxx, &wxy, &wyx, &wyy, &energy, &repulsive, &attractive}) a->resize(pairs + 1);
    }
  }
};

struct PairKernelInput {
  const double *x, *y, *vx, *vy, *diameter;
  const std::int32_t *first, *second;
  LeesEdwardsBox box;
  double cutoffFactor;  // pair cutoff in units of d_ij
  double damping;       // b
  double jump;          // velocity of the image one period up: rate * L
};

// Pairs [begin, end) of the half list into the buffer; returns the smallest r / d_ij seen.
// A flat loop with gathers, no data-dependent branches (a pair beyond the cutoff contributes
// an exact zero) and only local copies of the parameters, so that it vectorizes.
template <class Potential, bool kSample>
double pairKernel(const Potential& potential, const PairKernelInput& in, std::size_t begin,
                  std::size_t end, PairBuffer& buffer) {
  const double* __restrict px = in.x;
  const double* __restrict py = in.y;
  const double* __restrict pvx = in.vx;
  const double* __restrict pvy = in.vy;
  const double* __restrict pd = in.diameter;
  const std::int32_t* __restrict first = in.first;
  const std::int32_t* __restrict second = in.second;
  double* __restrict bfx = buffer.fx.data();
  double* __restrict bfy = buffer.fy.data();
  const LeesEdwardsBox box = in.box;
  const Potential pot = potential;
  const double cut = in.cutoffFactor, b = in.damping, jump = in.jump;
  double minX = 1.0;
#pragma omp simd reduction(min : minX)
  for (std::size_t p = begin; p < end; ++p) {
    const std::int32_t i = first[p], j = second[p];
    const auto mi = box.minimumImage(px[i] - px[j], py[i] - py[j]);
    const double r2 = mi.dx * mi.dx + mi.dy * mi.dy;
    const double dij = 0.5 * (pd[i] + pd[j]);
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
    bfx[p] = fx;
    bfy[p] = fy;
    if constexpr (kSample) {
      buffer.wxx[p] = mi.dx * fx;
      buffer.wxy[p] = mi.dx * fy;
      buffer.wyx[p] = mi.dy * fx;
      buffer.wyy[p] = mi.dy * fy;
      buffer.energy[p] = inside ? pot.energy(x) : 0.0;
      const bool repulsive = overlap || x == 1.0;
      buffer.repulsive[p] = inside && repulsive ? 1.0 : 0.0;
      buffer.attractive[p] = inside && !repulsive ? 1.0 : 0.0;
    }
  }
  return minX;
}

struct PairForceResult {
  long long brokenId = -1;  // a particle whose overlap passed the blow-up threshold
  bool nonFinite = false;   // a velocity became NaN or infinite in the closing half kick
};

// Forces (and, with kSample, the pair sums) for the current positions; with halfKick > 0 also
// the closing half kick v += halfKick f of velocity Verlet, fused to save a pass.
// Two passes: (1) every pair of the half list once, a flat loop without data-dependent branches
// (a pair beyond the cutoff contributes an exact zero) that the compiler vectorizes with
// gathers; (2) each particle sums its incident pairs in the order of the neighbours' ids.
// The force of a pair on its second particle is exactly minus that on its first (every term
// flips sign exactly under i <-> j), so the result is the full-list sum, bit for bit, for any
// thread count.
template <class Potential, bool kSample>
PairForceResult computePairForces(const Potential& potential, const ForceParams& fp,
                                  ParticleState& s, const LeesEdwardsBox& box,
                                  const NeighborList& list, PairBuffer& buffer, PairSums* sums,
                                  double halfKick = 0.0) {
  constexpr double kBlowUpOverlap = 0.1;  // r / d_ij below which the run is declared broken
  const std::size_t n = s.size();
  const std::size_t pairs = list.pairCount();
  buffer.resize(pairs, kSample);
  const PairKernelInput in{s.x.data(),      s.y.data(),       s.vx.data(),        s.vy.data(),
                           s.diameter.data(), list.pairFirst(), list.pairSecond(), box,
                           potential.cutoff(), fp.damping,      fp.rate * box.length()};
  double minX = 1.0;
  const int threads = engineThreads(n);
#pragma omp parallel num_threads(threads) reduction(min : minX)
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t begin = pairs * t / nt, end = pairs * (t + 1) / nt;
    minX = pairKernel<Potential, kSample>(potential, in, begin, end, buffer);
  }
  // Pass 2: per particle, in blocks whose sums stay in L1; row k adds the k-th incident pair of
  // every particle of the block (SIMD over particles), so each particle still adds its pairs in
  // the order of its neighbours' ids. The padding pair adds +0.
  const double* __restrict bfx = buffer.fx.data();
  const double* __restrict bfy = buffer.fy.data();
  constexpr std::size_t kBlock = NeighborList::kBlock;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  bool nonFinite = false;
#pragma omp parallel for schedule(static) reduction(|| : nonFinite) num_threads(engineThreads(n))
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const std::size_t i0 = blk * kBlock, len = std::min(kBlock, n - i0);
    double fx[kBlock] = {}, fy[kBlock] = {};
    const std::int32_t rows = list.blockRows(blk);
    for (std::int32_t k = 0; k < rows; ++k) {
      const std::int32_t* __restrict code = list.incidentRow(static_cast<std::size_t>(k)) + i0;
#pragma omp simd
      for (std::size_t l = 0; l < len; ++l) {
        const std::int32_t p = code[l] >> 1;
        const double sign = 1.0 - 2.0 * (code[l] & 1);
        fx[l] += sign * bfx[p];
        fy[l] += sign * bfy[p];
      }
    }
    double* __restrict outFx = s.fx.data() + i0;
    double* __restrict outFy = s.fy.data() + i0;
    std::copy(fx, fx + len, outFx);
    std::copy(fy, fy + len, outFy);
    if (halfKick > 0.0) {
      double* __restrict vx = s.vx.data() + i0;
      double* __restrict vy = s.vy.data() + i0;
#pragma omp simd reduction(|| : nonFinite)
      for (std::size_t l = 0; l < len; ++l) {
        vx[l] += halfKick * fx[l];
        vy[l] += halfKick * fy[l];
        nonFinite = nonFinite || !std::isfinite(vx[l] + vy[l]);
      }
    }
    if constexpr (kSample) {
      // each pair counted half on each of its particles (r_ij F_ij is the same from both sides)
      for (std::size_t l = 0; l < len; ++l) {
        const std::size_t i = i0 + l;
        double wxx = 0.0, wxy = 0.0, wyx = 0.0, wyy = 0.0, e = 0.0, rep = 0.0, att = 0.0;
        for (std::int32_t k = 0; k < list.count(i); ++k) {
          const auto p = static_cast<std::size_t>(list.incidentRow(static_cast<std::size_t>(k))[i] >> 1);
          wxx += 0.5 * buffer.wxx[p];
          wxy += 0.5 * buffer.wxy[p];
          wyx += 0.5 * buffer.wyx[p];
          wyy += 0.5 * buffer.wyy[p];
          e += 0.5 * buffer.energy[p];
          rep += 0.5 * buffer.repulsive[p];
          att += 0.5 * buffer.attractive[p];
        }
        sums->virialXX[i] = wxx;
        sums->virialXY[i] = wxy;
        sums->virialYX[i] = wyx;
        sums->virialYY[i] = wyy;
        sums->energy[i] = e;
        sums->repulsive[i] = rep;
        sums->attractive[i] = att;
      }
    }
  }
  PairForceResult result;
  result.nonFinite = nonFinite;
  if (minX >= kBlowUpOverlap) return result;
  // rare: name the lowest id among the particles of the offending pairs
  for (std::size_t p = 0; p < pairs; ++p) {
    const auto i = static_cast<std::size_t>(list.pairFirst()[p]);
    const auto j = static_cast<std::size_t>(list.pairSecond()[p]);
    const auto mi = box.minimumImage(s.x[i] - s.x[j], s.y[i] - s.y[j]);
    const double x = std::sqrt(mi.dx * mi.dx + mi.dy * mi.dy) / (0.5 * (s.diameter[i] + s.diameter[j]));
    if (x < kBlowUpOverlap) {
      const long long id = std::min(s.id[i], s.id[j]);
      result.brokenId = result.brokenId < 0 ? id : std::min(result.brokenId, id);
    }
  }
  return result;
}

}  // namespace rheoband::particle
