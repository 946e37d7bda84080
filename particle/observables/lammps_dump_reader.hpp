#pragma once
// Reader for LAMMPS text dumps ("dump custom" / write_dump) of 2D sheared runs, so that existing
// LAMMPS trajectories can be analysed without rerunning anything.
//
// Accepted: orthogonal ("BOX BOUNDS pp pp pp") or triclinic ("BOX BOUNDS xy xz yz ...") boxes with
// Lx = Ly; columns id, type, a position pair (x y, xu yu or xs ys), optional vx vy (0 if absent),
// optional image flags ix iy, and radius or diameter. Types: 1 small (species 0), 2 large
// (species 1). Each frame becomes the engine's data model: the cell is moved to the origin,
// positions are folded into [0, L)^2 with the Lees-Edwards rule (an image one period up is
// shifted by the tilt xy), the box strain is xy / L (so wrappedOffset() is the tilt up to a
// period), and unwrapX/unwrapY carry whatever unwrapping the columns allow (image flags or
// unwrapped coordinates), else zero.
#include <cstddef>
#include <string>
#include <vector>

#include "particle/box.hpp"
#include "particle/state.hpp"

namespace rheoband::particle {

struct LammpsFrame {
  long long timestep = 0;
  double tiltXy = 0.0;  // the dump's xy (a length)
  bool unwrapped = false;  // image flags or unwrapped coordinates were present
  LeesEdwardsBox box;
  ParticleState state;
};

struct LammpsReadOptions {
  std::size_t every = 1;       // keep every n-th frame
  std::size_t maxFrames = 0;   // 0: all
  // The run's shear rate. LAMMPS remaps an atom that left the cell through y (and its velocity,
  // with `fix deform ... remap v`) only when it rebuilds its neighbour lists, so a dump can hold
  // atoms just outside the cell. Folding one in by n periods in y also shifts its v_x by
  // -n rate L, the velocity of that Lees-Edwards image; 0 leaves velocities as dumped.
  double rate = 0.0;
};

std::vector<LammpsFrame> readLammpsDump(const std::string& path, const LammpsReadOptions& options = {});

}  // namespace rheoband::particle
