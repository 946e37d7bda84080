#pragma once
// Snapshots for viewers (OVITO, VMD): LAMMPS text dumps and GSD (HOOMD schema) files of the
// sheared cell. The two programs describe the same tilt differently:
//   LAMMPS: triclinic bounds with xy a length (the x offset of the top edge, a2 = (xy, Ly));
//   GSD/HOOMD: box = [Lx, Ly, Lz, xy, xz, yz] with xy a factor (a2 = (xy * Ly, Ly)).
// The engine's tilt is box.wrappedOffset() in [-L/2, L/2), a length like LAMMPS.
#include <cstdint>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include "particle/box.hpp"
#include "particle/state.hpp"

namespace rheoband::particle {

// The one conversion between the two tilt conventions (ly: the cell height Ly).
struct TiltConversion {
  static double gsdFromLammps(double lammpsXy, double ly);  // length -> factor
  static double lammpsFromGsd(double gsdXy, double ly);     // factor -> length
};

// One frame of a LAMMPS dump: "ITEM: BOX BOUNDS xy xz yz pp pp pp" with xlo = ylo = 0,
// xy = box.wrappedOffset(), columns `id type x y vx vy radius`, type 1 small, 2 large, positions
// folded into the triclinic cell. Velocities are written as stored (lab frame).
void writeLammpsDump(std::ostream& out, const ParticleState& state, const LeesEdwardsBox& box,
                     long long timestep);

// A GSD file in the HOOMD schema (file layer version 1.0, schema 1.4): per frame
// configuration/step, dimensions (= 2), box, particles/N, types ("S", "L"), typeid, position
// (centred box, folded into the triclinic cell, z = 0), velocity, diameter. The index and the
// name list are written at close(), so a file is complete only after close() or destruction.
class GsdWriter {
 public:
  explicit GsdWriter(const std::string& path);
  ~GsdWriter();
  GsdWriter(const GsdWriter&) = delete;
  GsdWriter& operator=(const GsdWriter&) = delete;
  void append(const ParticleState& state, const LeesEdwardsBox& box, std::uint64_t step);
  void close();

 private:
  struct Entry {
    std::uint64_t frame, n;
    std::int64_t location;
    std::uint32_t m;
    std::uint16_t id;
    std::uint8_t type;
  };
  void writeChunk(const std::string& name, std::uint8_t type, std::uint64_t n, std::uint32_t m,
                  const void* data, std::size_t bytes);
  std::string path_;
  std::ofstream file_;
  std::vector<std::string> names_;
  std::vector<Entry> index_;
  std::uint64_t frames_ = 0;
  bool closed_ = false;
};

}  // namespace rheoband::particle
