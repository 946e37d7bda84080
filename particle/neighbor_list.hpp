#pragma once
// Verlet list built from a cell list in the sheared (triclinic) frame of the Lees-Edwards cell:
// a half list, each pair once as (i, j) with i < j in memory order, the pairs of i contiguous
// and sorted by j. The force loop (pair_forces.hpp) sums every particle's pair forces in the
// memory order of its partners, whichever pairs happen to be listed (an unlisted or out-of-range
// pair adds an exact zero) and whichever thread computes them: with the memory order fixed by
// the step (Simulation reorders at fixed steps), runs, restarts and thread counts agree bit for
// bit.
//
// Rebuild rule, in the frame that moves with the imposed flow. Let Gamma be the strain since the
// build (the image offset moved by Gamma L) and D_i a particle's displacement since the build,
// less the affine one: D_i = (dU_i - Gamma (Y_i(0) - L/2), dY_i) in the unwrapped coordinates of
// the sheared plane (U = x + unwrapX, Y = y + unwrapY). Then every pair's minimum-image separation
// changed by exactly D_i - D_j + Gamma y_ij(0) x, across the y boundary too. A pair missing from
// the list was farther than r_list = r_cut + skin at the build, so it cannot be inside the cutoff
// while 2 max|D| + |Gamma| r_list < skin (less a margin of 1e-6 for round-off). Streaming along
// the flow is no displacement: in a large sheared box the list is not rebuilt every
// skin / (rate L dt) steps as it would be if the displacements were measured in the cell.
// Per step D_i changes by dt (w_x + rate D_y,i, w_y), w = (vx - rate (y - L/2), vy) the peculiar
// velocity at the half step (y before the step): so the integrator keeps the bound
// B += dt (max|w| + |rate| B) and measures max|D| only when B would rebuild
// (Simulation::listNeedsRebuild). When the list is rebuilt does not change the forces.
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "particle/box.hpp"
#include "particle/state.hpp"
#include "particle/thread_team.hpp"
#include "particle/threads.hpp"

namespace rheoband::particle {

// |D|^2 of the rebuild rule for a particle now at (uPlane, yPlane) = (x + unwrapX, y + unwrapY),
// at (refX, refY) at the build, after a strain since the build in a box of half height
// halfLength. One definition for the list's own check and the integrator's measurement.
inline double offFlowDisplacement2(double uPlane, double yPlane, double refX, double refY,
                                   double strain, double halfLength) {
  const double dx = uPlane - refX - strain * (refY - halfLength);
  const double dy = yPlane - refY;
  return dx * dx + dy * dy;
}

class NeighborList {
 public:
  // cutoffFactor: the pair cutoff in units of d_ij (1 + 2u); skin in units of length.
  NeighborList(double cutoffFactor, double skin) : cutoffFactor_(cutoffFactor), skin_(skin) {}

  bool needsRebuild(const ParticleState& s, const LeesEdwardsBox& box) const;
  // The same rule, given the largest |D|^2 (or a bound on it, as the integrator keeps).
  bool needsRebuild(double maxDisplacement2, const LeesEdwardsBox& box) const;
  // The largest |D|^2 since the build, with particle i at (x(i), y(i)) in the cell and s's
  // unwrapped coordinates (the integrator's positions may be in its records); infinite before
  // a build.
  template <class X, class Y>
  double maxDisplacement2(const ParticleState& s, const LeesEdwardsBox& box, X x, Y y) const {
    const std::size_t n = s.size();
    if (!valid_ || refX_.size() != n) return std::numeric_limits<double>::infinity();
    const double strain = strainSinceBuild(box), halfLength = 0.5 * box.length();
    const int threads = engineThreads(n);
    std::vector<ThreadResult> largest(static_cast<std::size_t>(threads));
    forEachRange(threads, n, [&](std::size_t t, std::size_t begin, std::size_t end) {
      double maxD2 = 0.0;
      for (std::size_t i = begin; i < end; ++i) {
        maxD2 = std::max(maxD2, offFlowDisplacement2(x(i) + s.unwrapX[i], y(i) + s.unwrapY[i],
                                                     refX_[i], refY_[i], strain, halfLength));
      }
      largest[t].value = maxD2;
    });
    double maxD2 = 0.0;
    for (const ThreadResult& r : largest) maxD2 = std::max(maxD2, r.value);
    return maxD2;
  }
  // Gamma of the rebuild rule: the strain by which the box moved since the build.
  double strainSinceBuild(const LeesEdwardsBox& box) const;
  // Builds the list; reorders the particle arrays by cell first when `reorder` is true.
  void build(ParticleState& s, const LeesEdwardsBox& box, bool reorder);

  // Pair p joins pairFirst()[p] < pairSecond()[p] (memory indices); the pairs of i are
  // [pairStart(i), pairStart(i + 1)), sorted by the second index.
  std::size_t pairCount() const { return pairFirst_.size(); }
  const std::int32_t* pairFirst() const { return pairFirst_.data(); }
  const std::int32_t* pairSecond() const { return pairSecond_.data(); }
  std::size_t pairStart(std::size_t i) const { return pairStart_[i]; }
  const std::size_t* pairStarts() const { return pairStart_.data(); }
  // d_ij = (d_i + d_j) / 2 of pair p (read contiguously by the force loop instead of gathered)
  const double* pairDiameter() const { return pairDiameter_.data(); }
  // With two particle sizes, d_ij of pair p is pairCodeDiameters()[pairCode()[p]] (same bits):
  // one byte per pair instead of eight for the packed kernel. Null otherwise.
  const std::uint8_t* pairCode() const { return diameters_.twoSizes ? pairCode_.data() : nullptr; }
  const double* pairCodeDiameters() const { return codeDiameter_.data(); }
  std::int32_t maxPairsPerParticle() const { return maxPairs_; }
  long long builds() const { return builds_; }
  double listRadius() const { return listRadius_; }  // r_list of the largest pair
  std::size_t memoryBytes() const;

 private:
  void buildCells(const ParticleState& s, const LeesEdwardsBox& box);
  void reorderByCell(ParticleState& s);
  void buildPairs(const ParticleState& s, const LeesEdwardsBox& box);

  double cutoffFactor_;
  double skin_;
  std::size_t stride_ = 8;  // scratch slots per particle for its pairs (grows on overflow)
  std::int32_t maxPairs_ = 0;
  std::vector<std::int32_t> counts_, scratch_;
  std::vector<std::int32_t> pairFirst_, pairSecond_;
  std::vector<std::size_t> pairStart_;
  std::vector<double> pairDiameter_;
  std::vector<std::uint8_t> pairCode_;
  std::array<double, 4> codeDiameter_{};
  // The smallest and largest diameter at the last build, and whether every particle has one of
  // the two.
  struct DiameterRange {
    double small = 1.0, large = 1.0;
    bool twoSizes = false;
  };
  static DiameterRange diameterRange(const ParticleState& s);
  DiameterRange diameters_;
  // reference positions (unwrapped) and image offset of the last build
  std::vector<double> refX_, refY_;
  double refOffset_ = 0.0;
  double listRadius_ = 0.0;
  bool valid_ = false;
  long long builds_ = 0;
  // cells in the sheared frame: s = x - t y (t = wrapped offset / L), wrapped into [0, L)
  int cellsX_ = 0, cellsY_ = 0;
  std::vector<std::int32_t> cellOf_, cellStart_, cellParticles_;
  std::vector<std::int32_t> threadCellCount_;  // per thread and cell: count, then first slot
  std::vector<double> cellX_, cellY_, cellD_;  // x, y, diameter of cellParticles_[k]
};

}  // namespace rheoband::particle
