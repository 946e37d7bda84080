#pragma once
// Full Verlet list (every pair stored from both sides) built from a cell list in the sheared
// (triclinic) frame of the Lees-Edwards cell. A full list lets each particle sum its own force
// with no write conflicts; each particle's neighbours are sorted by id, so every force is the
// same sum in the same order whatever the thread count, the memory order of the particles or the
// step at which the list was built: runs, restarts and thread counts agree bit for bit.
//
// Rebuild rule: a pair missing from the list is farther than r_cut + skin at the build; since
// then its separation shrank by at most 2 * max displacement + |change of the image offset|
// (pairs across the y boundary feel the offset). The list is rebuilt before that sum reaches
// the skin.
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
  // Builds the list; reorders the particle arrays by cell first when `reorder` is true.
  void build(ParticleState& s, const LeesEdwardsBox& box, bool reorder);

  std::int32_t count(std::size_t i) const { return counts_[i]; }
  const std::int32_t* neighbors(std::size_t i) const { return &neighbors_[i * stride_]; }
  long long builds() const { return builds_; }
  std::size_t memoryBytes() const;

 private:
  void buildCells(const ParticleState& s, const LeesEdwardsBox& box);
  void reorderByCell(ParticleState& s);

  double cutoffFactor_;
  double skin_;
  std::size_t stride_ = 16;
  std::vector<std::int32_t> counts_;
  std::vector<std::int32_t> neighbors_;
  // reference (unwrapped) positions and image offset of the last build
  std::vector<double> refX_, refY_;
  double refOffset_ = 0.0;
  bool valid_ = false;
  long long builds_ = 0;
  // cells in the sheared frame: s = x - t y (t = wrapped offset / L), wrapped into [0, L)
  int cellsX_ = 0, cellsY_ = 0;
  std::vector<std::int32_t> cellOf_, cellStart_, cellParticles_;
};

}  // namespace rheoband::particle
