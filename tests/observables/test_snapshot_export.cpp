// Exports and the LAMMPS reader: the tilt conversion, a dump written and read back, a GSD file
// parsed independently of the writer, and a dump made by LAMMPS itself (fixture).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "particle/observables/gsd_reader.hpp"
#include "particle/observables/lammps_dump_reader.hpp"
#include "particle/observables/snapshot_export.hpp"
#include "particle/observables/structure_factor.hpp"

namespace rheoband::particle {
namespace {

ParticleState randomState(std::size_t n, double length, unsigned seed) {
  ParticleState s;
  s.resize(n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t j = 0; j < n; ++j) {
    s.x[j] = length * u(rng);
    s.y[j] = length * u(rng);
    s.vx[j] = u(rng) - 0.5;
    s.vy[j] = u(rng) - 0.5;
    s.species[j] = static_cast<std::uint8_t>(j % 2);
    s.diameter[j] = s.species[j] == 0 ? 1.0 : 1.4;
    s.id[j] = static_cast<std::int32_t>(n - j);  // ids need not follow the array order
  }
  return s;
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("rheoband_obs_" + std::to_string(::getpid()) + "_" + name)).string();
}

TEST(TiltConversion, LengthAndFactorDescribeTheSameTopEdge) {
  const double ly = 37.0;
  for (double xy : {-18.5, -3.25, 0.0, 7.0, 18.4}) {
    const double factor = TiltConversion::gsdFromLammps(xy, ly);
    // HOOMD's a2 = (xy_factor * Ly, Ly) must be LAMMPS's a2 = (xy, Ly)
    EXPECT_DOUBLE_EQ(factor * ly, xy);
    EXPECT_DOUBLE_EQ(TiltConversion::lammpsFromGsd(factor, ly), xy);
  }
  EXPECT_THROW(TiltConversion::gsdFromLammps(1.0, 0.0), std::invalid_argument);
}

// Periodic distance of two cell positions under the Lees-Edwards rule.
double separation(const LeesEdwardsBox& box, double x1, double y1, double x2, double y2) {
  const auto d = box.minimumImage(x1 - x2, y1 - y2);
  return std::hypot(d.dx, d.dy);
}

TEST(LammpsDump, WrittenFramesReadBackAsTheSamePeriodicConfiguration) {
  const double length = 15.0;
  const std::string path = tempPath("roundtrip.dump");
  std::vector<ParticleState> states;
  std::vector<LeesEdwardsBox> boxes;
  {
    std::ofstream out(path);
    for (int f = 0; f < 2; ++f) {
      LeesEdwardsBox box(length);
      box.setStrain(f == 0 ? 0.3 : 1.7);  // wrapped tilts +0.3 L and -0.3 L
      states.push_back(randomState(50, length, 5u + static_cast<unsigned>(f)));
      boxes.push_back(box);
      writeLammpsDump(out, states.back(), box, 1000 * f);
    }
  }
  {
    // As written: every atom inside the triclinic cell, x - xy y / Ly in [0, Lx).
    std::ifstream in(path);
    std::string line;
    std::size_t frame = 0, atoms = 0;
    while (std::getline(in, line)) {
      if (line.rfind("ITEM: ATOMS", 0) != 0) continue;
      const double xy = boxes[frame++].wrappedOffset();
      for (int a = 0; a < 50 && std::getline(in, line); ++a, ++atoms) {
        std::istringstream row(line);
        double id = 0, type = 0, x = 0, y = 0;
        row >> id >> type >> x >> y;
        EXPECT_GE(y, 0.0);
        EXPECT_LT(y, length);
        EXPECT_GE(x - xy * y / length, -1e-12);
        EXPECT_LT(x - xy * y / length, length + 1e-12);
      }
    }
    EXPECT_EQ(atoms, 100u);
  }
  const auto frames = readLammpsDump(path);
  std::filesystem::remove(path);
  ASSERT_EQ(frames.size(), 2u);
  for (std::size_t f = 0; f < 2; ++f) {
    const auto& a = states[f];
    const auto& b = frames[f].state;
    EXPECT_EQ(frames[f].timestep, static_cast<long long>(1000 * f));
    EXPECT_NEAR(frames[f].box.wrappedOffset(), boxes[f].wrappedOffset(), 1e-12);
    EXPECT_DOUBLE_EQ(frames[f].box.length(), length);
    ASSERT_EQ(b.size(), a.size());
    for (std::size_t j = 0; j < a.size(); ++j) {
      EXPECT_EQ(b.id[j], a.id[j]);
      EXPECT_EQ(b.species[j], a.species[j]);
      EXPECT_DOUBLE_EQ(b.diameter[j], a.diameter[j]);
      EXPECT_DOUBLE_EQ(b.vx[j], a.vx[j]);
      EXPECT_GE(b.x[j], 0.0);
      EXPECT_LT(b.x[j], length);
      EXPECT_GE(b.y[j], 0.0);
      EXPECT_LT(b.y[j], length);
      // the same point of the periodic Lees-Edwards lattice
      EXPECT_NEAR(separation(boxes[f], a.x[j], a.y[j], b.x[j], b.y[j]), 0.0, 1e-9);
    }
  }
}

TEST(LammpsDump, EveryFrameOfATiltedRunHasExactlyTheSameBoxLength) {
  // Bounds as LAMMPS wrote them in two frames of one run (the anchor in.shear, N = 400): Lx
  // recovered through the tilt arithmetic differs in the last bit between them, and the
  // observables refuse a box that changes. The reader takes L from the y bounds.
  const std::string path = tempPath("tilts.dump");
  {
    std::ofstream out(path);
    for (const char* x : {"0.0000000000000000e+00 2.8929574537423079e+01 4.8215957562371798e+00",
                          "0.0000000000000000e+00 3.2304691566789103e+01 8.1967127856032072e+00"}) {
      out << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS xy xz yz pp pp pp\n" << x
          << "\n0.0000000000000000e+00 2.4107978781185899e+01 0.0000000000000000e+00\n"
             "-5.0000000000000000e-01 5.0000000000000000e-01 0.0000000000000000e+00\n"
             "ITEM: ATOMS id type x y radius\n1 1 3.0 4.0 0.5\n";
    }
  }
  const auto frames = readLammpsDump(path);
  std::filesystem::remove(path);
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].box.length(), frames[1].box.length());
  EXPECT_EQ(frames[0].box.length(), 2.4107978781185899e+01);
}

TEST(LammpsDump, RejectsNonSquareBoxesAndUnknownTypes) {
  const std::string path = tempPath("bad.dump");
  {
    std::ofstream out(path);
    out << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 12\n-0.5 0.5\n"
           "ITEM: ATOMS id type x y radius\n1 1 1 1 0.5\n";
  }
  EXPECT_THROW(readLammpsDump(path), std::invalid_argument);
  {
    std::ofstream out(path);
    out << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 10\n0 10\n-0.5 0.5\n"
           "ITEM: ATOMS id type x y radius\n1 3 1 1 0.5\n";
  }
  EXPECT_THROW(readLammpsDump(path), std::invalid_argument);
  std::filesystem::remove(path);
}

// An independent reader of the GSD container, following the published layout.
struct GsdChunk {
  std::uint64_t frame, n;
  std::int64_t location;
  std::uint32_t m;
  std::uint16_t id;
  std::uint8_t type;
};

TEST(GsdWriter, FileFollowsTheGsdLayoutWithTwoDimensionsAndTiltAsAFraction) {
  const double length = 12.0;
  const std::string path = tempPath("frames.gsd");
  LeesEdwardsBox box(length);
  box.setStrain(0.8);  // wrapped tilt -0.2 L
  const ParticleState s = randomState(20, length, 3);
  {
    GsdWriter writer(path);
    writer.append(s, box, 0);
    writer.append(s, box, 500);
  }
  std::ifstream in(path, std::ios::binary);
  in.seekg(0, std::ios::end);
  std::vector<char> bytes(static_cast<std::size_t>(in.tellg()));
  in.seekg(0);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  std::filesystem::remove(path);
  ASSERT_GE(bytes.size(), 256u);
  auto read = [&](std::size_t at, auto& value) { std::memcpy(&value, bytes.data() + at, sizeof value); };
  std::uint64_t magic = 0, indexLocation = 0, indexEntries = 0, namesLocation = 0, nameEntries = 0;
  std::uint32_t schemaVersion = 0, gsdVersion = 0;
  read(0, magic);
  read(8, indexLocation);
  read(16, indexEntries);
  read(24, namesLocation);
  read(32, nameEntries);
  read(40, schemaVersion);
  read(44, gsdVersion);
  EXPECT_EQ(magic, 0x65DF65DF65DF65DFULL);
  EXPECT_EQ(gsdVersion, 1u << 16);
  EXPECT_EQ(std::string(bytes.data() + 112), "hoomd");
  std::vector<std::string> names;
  for (std::uint64_t i = 0; i < nameEntries; ++i) {
    const std::string name(bytes.data() + namesLocation + 64 * i);
    if (!name.empty()) names.push_back(name);
  }
  std::map<std::pair<std::uint64_t, std::string>, GsdChunk> chunks;
  for (std::uint64_t i = 0; i < indexEntries; ++i) {
    GsdChunk c{};
    const std::size_t at = indexLocation + 32 * i;
    read(at, c.frame);
    read(at + 8, c.n);
    read(at + 16, c.location);
    read(at + 24, c.m);
    read(at + 28, c.id);
    read(at + 30, c.type);
    if (c.location == 0) break;
    ASSERT_LT(c.id, names.size());
    ASSERT_LT(c.frame, indexEntries);
    chunks[{c.frame, names[c.id]}] = c;
  }
  for (std::uint64_t frame : {0u, 1u}) {
    const auto dims = chunks.at({frame, "configuration/dimensions"});
    EXPECT_EQ(static_cast<int>(static_cast<std::uint8_t>(bytes[static_cast<std::size_t>(dims.location)])), 2);
    const auto boxChunk = chunks.at({frame, "configuration/box"});
    ASSERT_EQ(boxChunk.n * boxChunk.m, 6u);
    ASSERT_EQ(boxChunk.type, 9);  // float
    float b[6];
    std::memcpy(b, bytes.data() + boxChunk.location, sizeof b);
    EXPECT_FLOAT_EQ(b[0], static_cast<float>(length));
    EXPECT_FLOAT_EQ(b[1], static_cast<float>(length));
    EXPECT_FLOAT_EQ(b[3], static_cast<float>(box.wrappedOffset() / length));  // fraction of Ly
    const auto pos = chunks.at({frame, "particles/position"});
    ASSERT_EQ(pos.n, s.size());
    ASSERT_EQ(pos.m, 3u);
    std::vector<float> p(3 * s.size());
    std::memcpy(p.data(), bytes.data() + pos.location, p.size() * 4);
    for (std::size_t j = 0; j < s.size(); ++j) {
      // centred box: the same periodic point after shifting back by L/2
      const double x = p[3 * j] + 0.5 * length, y = p[3 * j + 1] + 0.5 * length;
      EXPECT_NEAR(separation(box, s.x[j], s.y[j], x, y), 0.0, 1e-4);
      EXPECT_EQ(p[3 * j + 2], 0.0F);
      // inside HOOMD's centred triclinic box: fractional coordinates in [-1/2, 1/2)
      const double f2 = p[3 * j + 1] / length, f1 = (p[3 * j] - b[3] * length * f2) / length;
      EXPECT_GE(f2, -0.5 - 1e-6);
      EXPECT_LT(f2, 0.5 + 1e-6);
      EXPECT_GE(f1, -0.5 - 1e-6);
      EXPECT_LT(f1, 0.5 + 1e-6);
    }
  }
  std::uint64_t step = 0;
  std::memcpy(&step, bytes.data() + chunks.at({1, "configuration/step"}).location, 8);
  EXPECT_EQ(step, 500u);
}

TEST(LammpsDump, ReadsADumpWrittenByLammpsItself) {
  // fixtures/lammps_shear.dump: bench/lammps/in.shear (N = 400) with
  // write_dump ... id type x y vx vy radius; see fixtures/README.md.
  const auto frames = readLammpsDump(std::string(RHEOBAND_OBS_FIXTURES) + "/lammps_shear.dump");
  ASSERT_EQ(frames.size(), 1u);
  const auto& f = frames.front();
  ASSERT_EQ(f.state.size(), 400u);
  std::size_t small = 0;
  double area = 0.0;
  for (std::size_t j = 0; j < f.state.size(); ++j) {
    small += f.state.species[j] == 0 ? 1 : 0;
    EXPECT_DOUBLE_EQ(f.state.diameter[j], f.state.species[j] == 0 ? 1.0 : 1.4);
    EXPECT_GE(f.state.x[j], 0.0);
    EXPECT_LT(f.state.x[j], f.box.length());
    EXPECT_GE(f.state.y[j], 0.0);
    EXPECT_LT(f.state.y[j], f.box.length());
    area += 0.25 * 3.141592653589793 * f.state.diameter[j] * f.state.diameter[j];
  }
  EXPECT_EQ(small, 200u);
  // the anchor builds its box from phi: L^2 = sum(pi R^2) / phi with phi = 0.8
  EXPECT_NEAR(area / f.box.area(), 0.8, 1e-9);
  StructureFactor sf;
  sf.sample(f.state, f.box);
  const auto r = sf.result();
  ASSERT_FALSE(r.q.empty());
  for (std::size_t b = 0; b < r.q.size(); ++b)
    EXPECT_NEAR(r.S[b], 0.5 * (r.S00[b] + r.S11[b]) + r.S01[b], 1e-12 * (1.0 + r.S[b]));
}

TEST(GsdReader, ReadsBackWhatGsdWriterWrote) {
  const double length = 14.0;
  const std::string path = tempPath("roundtrip.gsd");
  LeesEdwardsBox box(length);
  box.setStrain(2.35);  // wrapped tilt 0.35 L
  const ParticleState s = randomState(40, length, 8);
  {
    GsdWriter writer(path);
    writer.append(s, box, 7);
  }
  const auto frames = readGsd(path);
  std::filesystem::remove(path);
  ASSERT_EQ(frames.size(), 1u);
  const auto& f = frames.front();
  EXPECT_EQ(f.timestep, 7);
  EXPECT_NEAR(f.box.wrappedOffset(), box.wrappedOffset(), 1e-5);
  ASSERT_EQ(f.state.size(), s.size());
  for (std::size_t j = 0; j < s.size(); ++j) {
    EXPECT_EQ(f.state.species[j], s.species[j]);
    EXPECT_NEAR(f.state.diameter[j], s.diameter[j], 1e-6);
    EXPECT_NEAR(f.state.vy[j], s.vy[j], 1e-6);
    EXPECT_NEAR(separation(box, s.x[j], s.y[j], f.state.x[j], f.state.y[j]), 0.0, 1e-4);
  }
}

TEST(GsdReader, ReadsAFileWrittenByTheOfficialGsdLibrary) {
  // fixtures/hoomd_frames.gsd from fixtures/make_gsd_fixture.py (python3-gsd 2.7, layer 2.0)
  const auto frames = readGsd(std::string(RHEOBAND_OBS_FIXTURES) + "/hoomd_frames.gsd");
  ASSERT_EQ(frames.size(), 2u);
  const double px[6] = {-4.0, -1.0, 0.5, 2.0, 3.5, 4.9}, py[6] = {-4.5, -2.0, 0.0, 1.5, 3.0, 4.9};
  const double tilts[2] = {0.3, -0.2};
  for (std::size_t f = 0; f < 2; ++f) {
    const auto& fr = frames[f];
    EXPECT_EQ(fr.timestep, static_cast<long long>(1000 * f));
    EXPECT_NEAR(fr.tiltXy, tilts[f] * 10.0, 1e-6);  // the factor becomes a length
    LeesEdwardsBox box(10.0);
    box.setStrain(tilts[f]);
    ASSERT_EQ(fr.state.size(), 6u);
    for (std::size_t j = 0; j < 6; ++j) {
      EXPECT_EQ(fr.state.species[j], j % 2);
      EXPECT_NEAR(fr.state.diameter[j], j % 2 == 0 ? 1.0 : 1.4, 1e-6);
      EXPECT_NEAR(fr.state.vx[j], 0.1 * static_cast<double>(j), 1e-6);
      EXPECT_NEAR(separation(box, px[j] + 5.0, py[j] + 5.0, fr.state.x[j], fr.state.y[j]), 0.0, 1e-5);
    }
  }
}

}  // namespace
}  // namespace rheoband::particle
