#pragma once
// Verlet list built from a cell list in the sheared (triclinic) frame of the Lees-Edwards cell,
// held two ways:
//  - the pairs, each once (i < j in memory order): the force loop computes every pair force once
//    into a per-pair buffer, a flat loop that vectorizes;
//  - per particle, its incident pairs in the order of the neighbours' ids, each with the sign of
//    the pair force on that particle: the per-particle sums read the buffer in that order.
// The force on i is then the same sum in the same order (the pair force on j is exactly minus
// the one on i) whatever the thread count, the memory order of the particles or the step at
// which the list was built: runs, restarts and thread counts agree bit for bit.
//
// Rebuild rule: a pair missing from the list was farther than r_cut + skin at the build; since
// then its separation shrank by at most 2 * max displacement, plus, for pairs whose minimum
// image crosses the y boundary, the change of the image offset. Those pairs can only lie in the
// two edge rows of cells, where the list keeps pairs up to an extra x distance (the offset
// slack, one cell width). The list is rebuilt when 2 * max displacement reaches the skin or the
// offset has moved by the slack: in a large sheared box (offset speed rate * L) the offset no
// longer forces a rebuild every skin / (rate L dt) steps.
#include <cstdint>
#include <vector>

#include "particle/box.hpp"
#include "particle/state.hpp"
#include "particle/threads.hpp"

namespace rheoband::particle {

class NeighborList {
 public:
  // cutoffFactor: the pair cutoff in units of d_ij (1 + 2u); skin in units of length.
  NeighborList(double cutoffFactor, double skin) : cutoffFactor_(cutoffFactor), skin_(skin) {}

  bool needsRebuild(const ParticleState& s, const LeesEdwardsBox& box) const;
  // The same rule, given the largest squared displacement since the build (the integrator
  // measures it while it moves the particles, saving a pass).
  bool needsRebuild(double maxDisplacement2, const LeesEdwardsBox& box) const;
  // Displacements since the build are measured in the cell frame: x + cellShiftX - referenceX
  // and y + unwrapY - referenceY, where cellShiftX (zeroed at each build, kept up to date by the
  // integrator) undoes the x wraps and Lees-Edwards shifts of the remap. This is not the
  // unwrapped x of the sheared plane (state.unwrapX), which also carries the velocity jump of a
  // particle that crossed: that would count streaming as displacement. Null before a build.
  const double* referenceX() const { return valid_ ? refX_.data() : nullptr; }
  const double* referenceY() const { return valid_ ? refY_.data() : nullptr; }
  double* cellShiftX() { return valid_ ? shiftX_.data() : nullptr; }
  std::size_t referenceSize() const { return refX_.size(); }
  // Builds the list; reorders the particle arrays by cell first when `reorder` is true.
  void build(ParticleState& s, const LeesEdwardsBox& box, bool reorder);

  // Full list: the neighbours of i, sorted by id.
  std::int32_t count(std::size_t i) const { return counts_[i]; }
  const std::int32_t* neighbors(std::size_t i) const { return &neighbors_[i * stride_]; }
  // Half list: pair p joins pairFirst()[p] < pairSecond()[p] (memory indices).
  std::size_t pairCount() const { return pairFirst_.size(); }
  const std::int32_t* pairFirst() const { return pairFirst_.data(); }
  const std::int32_t* pairSecond() const { return pairSecond_.data(); }
  // The k-th incident pair of i (same order as neighbors(i)), coded 2 p + sign: sign 0 if i is
  // the pair's first particle (force +F_p on i), 1 if second (-F_p). Stored k-major (row k
  // holds the k-th pair of every particle, so a row is read contiguously by SIMD lanes) with
  // maxCount() rows; entries k >= count(i) are 2 pairCount(), a padding pair of zero force.
  const std::int32_t* incidentRow(std::size_t k) const { return &incident_[k * counts_.size()]; }
  std::int32_t maxCount() const { return maxCount_; }
  // Particles are summed in blocks of kBlock (memory order, i.e. by cell); the rows a block
  // needs is the largest count in it (edge-row particles, with more pairs, sit in few blocks).
  static constexpr std::size_t kBlock = 256;
  std::int32_t blockRows(std::size_t block) const { return blockRows_[block]; }
  long long builds() const { return builds_; }
  // x distance by which the image offset may move before a rebuild (see the rebuild rule)
  double offsetSlack() const { return offsetSlack_; }
  std::size_t memoryBytes() const;

 private:
  void buildCells(const ParticleState& s, const LeesEdwardsBox& box);
  void reorderByCell(ParticleState& s);
  void buildPairs(std::size_t n);

  double cutoffFactor_;
  double skin_;
  std::size_t stride_ = 16;
  std::int32_t maxCount_ = 0;
  std::vector<std::int32_t> blockRows_;
  std::vector<std::int32_t> counts_;
  std::vector<std::int32_t> neighbors_;
  std::vector<std::int32_t> pairFirst_, pairSecond_, pairStart_, incident_;
  // reference positions (cell frame) and image offset of the last build
  std::vector<double> refX_, refY_, shiftX_;
  double refOffset_ = 0.0;
  bool valid_ = false;
  long long builds_ = 0;
  // cells in the sheared frame: s = x - t y (t = wrapped offset / L), wrapped into [0, L)
  int cellsX_ = 0, cellsY_ = 0;
  int edgeReachX_ = 1;        // cell columns searched in x from an edge row
  double offsetSlack_ = 0.0;  // extra x distance kept for edge-row pairs
  bool isEdgeRow(int cy) const { return cy == 0 || cy == cellsY_ - 1; }
  std::vector<std::int32_t> cellOf_, cellStart_, cellParticles_;
};

}  // namespace rheoband::particle
