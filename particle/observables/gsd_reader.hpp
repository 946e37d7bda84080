#pragma once
// Reader for GSD files in the HOOMD schema (file layer 1.x and 2.x), so `rheoband analyze` takes
// HOOMD runs and the files GsdWriter makes. Per frame it needs configuration/box (square,
// Lx = Ly), particles/N and particles/position; typeid (0 small, 1 large), diameter (default 1)
// and velocity (default 0) are optional. A chunk missing from a frame is taken from frame 0, as
// the schema says. Positions (a centred box) are moved to [0, L)^2 and folded with the
// Lees-Edwards rule; the tilt factor xy becomes the strain xy (offset xy * Ly).
#include <string>
#include <vector>

#include "particle/observables/lammps_dump_reader.hpp"

namespace rheoband::particle {

// Frames in the same form as the LAMMPS reader (timestep = configuration/step, tiltXy as a length).
std::vector<LammpsFrame> readGsd(const std::string& path, const LammpsReadOptions& options = {});

}  // namespace rheoband::particle
