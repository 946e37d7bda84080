#pragma once
// Cavities along the gradient direction: the share of each bin's area that lies in a cavity.
//
// A cavity is the union of all probe disks (radius `probeRadius`, by default a small particle's)
// that fit between the particles without overlapping any. Interstices of a packing too narrow
// for the probe are not cavities; a crack or a void is. The particle phase's own density in a
// bin is then area fraction / (1 - cavity fraction): a band that dilates by opening voids keeps
// its particle phase dense, a band that dilates uniformly does not (docs/observables.md).
//
// Computed on a square lattice of about `spacing` (exactly L / M, M = ceil(L / spacing)) in the
// Lees-Edwards cell: a lattice point is an accessible probe centre when no particle lies within
// R_i + probeRadius of it; a point is in a cavity when an accessible centre lies within
// probeRadius. A lattice point's row gives its bin. Distances use the Lees-Edwards images, so a
// cavity across the y boundary is one cavity.
#include <cstddef>
#include <vector>

#include "particle/box.hpp"
#include "particle/state.hpp"

namespace rheoband::particle {

struct CavityOptions {
  int bins = 50;
  double probeRadius = 0.5;
  double spacing = 0.1;
};

struct CavitySample {
  std::vector<double> fraction;  // per bin: cavity points / lattice points of the bin
  double total = 0.0;            // over the whole cell
  double latticeSpacing = 0.0;   // L / M
};

class CavityProfile {
 public:
  explicit CavityProfile(CavityOptions options = {});
  CavitySample sample(const ParticleState& state, const LeesEdwardsBox& box) const;

 private:
  CavityOptions options_;
};

}  // namespace rheoband::particle
