#include "particle/observables/snapshot_export.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace rheoband::particle {

namespace {

// Folds a position into the cell {origin + f1 a1 + f2 a2, 0 <= f1, f2 < 1} with a1 = (L, 0),
// a2 = (tilt, L), by whole lattice vectors only (so the periodic configuration is unchanged).
void foldTriclinic(double& x, double& y, double length, double tilt, double originX, double originY) {
  double f2 = (y - originY) / length;
  double f1 = (x - originX - tilt * f2) / length;
  f2 -= std::floor(f2);
  f1 -= std::floor(f1);
  y = originY + f2 * length;
  x = originX + f1 * length + tilt * f2;
}

constexpr std::uint64_t kGsdMagic = 0x65DF65DF65DF65DFULL;
constexpr std::uint8_t kUint8 = 1, kUint32 = 3, kUint64 = 4, kInt8 = 5, kFloat = 9;

}  // namespace

double TiltConversion::gsdFromLammps(double lammpsXy, double ly) {
  if (!(ly > 0.0))
    throw std::invalid_argument(fmt::format("tilt conversion: Ly = {} is outside the allowed range (0, inf)", ly));
  return lammpsXy / ly;
}

double TiltConversion::lammpsFromGsd(double gsdXy, double ly) {
  if (!(ly > 0.0))
    throw std::invalid_argument(fmt::format("tilt conversion: Ly = {} is outside the allowed range (0, inf)", ly));
  return gsdXy * ly;
}

void writeLammpsDump(std::ostream& out, const ParticleState& state, const LeesEdwardsBox& box,
                     long long timestep) {
  const double length = box.length();
  const double xy = box.wrappedOffset();
  out << "ITEM: TIMESTEP\n" << timestep << "\nITEM: NUMBER OF ATOMS\n" << state.size() << '\n';
  out << "ITEM: BOX BOUNDS xy xz yz pp pp pp\n";
  // LAMMPS writes the bounding box of the tilted cell, plus the tilt.
  out << fmt::format("{:.17g} {:.17g} {:.17g}\n", std::min(0.0, xy), length + std::max(0.0, xy), xy);
  out << fmt::format("{:.17g} {:.17g} {:.17g}\n", 0.0, length, 0.0);
  out << fmt::format("{:.17g} {:.17g} {:.17g}\n", -0.5, 0.5, 0.0);
  out << "ITEM: ATOMS id type x y vx vy radius\n";
  for (std::size_t j = 0; j < state.size(); ++j) {
    double x = state.x[j], y = state.y[j];
    foldTriclinic(x, y, length, xy, 0.0, 0.0);  // LAMMPS: the cell spans (xlo, ylo) + f a
    out << fmt::format("{} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}\n", state.id[j],
                       state.species[j] == 0 ? 1 : 2, x, y, state.vx[j], state.vy[j],
                       0.5 * state.diameter[j]);
  }
}

GsdWriter::GsdWriter(const std::string& path) : path_(path), file_(path, std::ios::binary | std::ios::trunc) {
  if (!file_) throw std::runtime_error(fmt::format("cannot write GSD file {}", path));
  const std::array<char, 256> blank{};  // the header, rewritten at close()
  file_.write(blank.data(), blank.size());
}

GsdWriter::~GsdWriter() {
  try {
    close();
  } catch (...) {
    // A destructor must not throw; an explicit close() reports the error.
  }
}

void GsdWriter::writeChunk(const std::string& name, std::uint8_t type, std::uint64_t n,
                           std::uint32_t m, const void* data, std::size_t bytes) {
  auto it = std::find(names_.begin(), names_.end(), name);
  const auto id = static_cast<std::uint16_t>(it - names_.begin());
  if (it == names_.end()) names_.push_back(name);
  const auto location = static_cast<std::int64_t>(file_.tellp());
  file_.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
  index_.push_back({frames_, n, location, m, id, type});
}

void GsdWriter::append(const ParticleState& state, const LeesEdwardsBox& box, std::uint64_t step) {
  if (closed_) throw std::logic_error("GsdWriter::append after close");
  const double length = box.length();
  const double tilt = box.wrappedOffset();
  const auto n = static_cast<std::uint32_t>(state.size());
  writeChunk("configuration/step", kUint64, 1, 1, &step, sizeof step);
  const std::uint8_t dimensions = 2;
  writeChunk("configuration/dimensions", kUint8, 1, 1, &dimensions, 1);
  const std::array<float, 6> boxData{static_cast<float>(length), static_cast<float>(length), 1.0F,
                                     static_cast<float>(TiltConversion::gsdFromLammps(tilt, length)),
                                     0.0F, 0.0F};
  writeChunk("configuration/box", kFloat, 6, 1, boxData.data(), sizeof boxData);
  writeChunk("particles/N", kUint32, 1, 1, &n, sizeof n);
  const std::array<std::int8_t, 4> types{'S', 0, 'L', 0};
  writeChunk("particles/types", kInt8, 2, 2, types.data(), types.size());
  std::vector<std::uint32_t> typeId(n);
  std::vector<float> position(3 * static_cast<std::size_t>(n), 0.0F), velocity(position.size(), 0.0F),
      diameter(n);
  for (std::size_t j = 0; j < n; ++j) {
    // HOOMD boxes are centred: the cell is f a1 + f a2 with -1/2 <= f < 1/2, whose corner is
    // -(a1 + a2)/2. Translating every particle by (-L/2, -L/2) first keeps the picture centred.
    double x = state.x[j] - 0.5 * length, y = state.y[j] - 0.5 * length;
    foldTriclinic(x, y, length, tilt, -0.5 * (length + tilt), -0.5 * length);
    typeId[j] = state.species[j] == 0 ? 0U : 1U;
    position[3 * j] = static_cast<float>(x);
    position[3 * j + 1] = static_cast<float>(y);
    velocity[3 * j] = static_cast<float>(state.vx[j]);
    velocity[3 * j + 1] = static_cast<float>(state.vy[j]);
    diameter[j] = static_cast<float>(state.diameter[j]);
  }
  writeChunk("particles/typeid", kUint32, n, 1, typeId.data(), typeId.size() * 4);
  writeChunk("particles/position", kFloat, n, 3, position.data(), position.size() * 4);
  writeChunk("particles/velocity", kFloat, n, 3, velocity.data(), velocity.size() * 4);
  writeChunk("particles/diameter", kFloat, n, 1, diameter.data(), diameter.size() * 4);
  ++frames_;
  if (!file_) throw std::runtime_error(fmt::format("writing GSD file {} failed", path_));
}

void GsdWriter::close() {
  if (closed_) return;
  closed_ = true;
  // Index: 32-byte entries (frame u64, N u64, location i64, M u32, id u16, type u8, flags u8),
  // sorted by frame, ended by an entry with location 0; readers require more allocated entries
  // than frames.
  const std::uint64_t indexEntries = index_.size() + frames_ + 1;
  const auto indexLocation = static_cast<std::uint64_t>(file_.tellp());
  for (const auto& e : index_) {
    std::array<char, 32> raw{};
    std::memcpy(raw.data(), &e.frame, 8);
    std::memcpy(raw.data() + 8, &e.n, 8);
    std::memcpy(raw.data() + 16, &e.location, 8);
    std::memcpy(raw.data() + 24, &e.m, 4);
    std::memcpy(raw.data() + 28, &e.id, 2);
    std::memcpy(raw.data() + 30, &e.type, 1);
    file_.write(raw.data(), raw.size());
  }
  const std::vector<char> zeros(32 * (indexEntries - index_.size()), 0);
  file_.write(zeros.data(), static_cast<std::streamsize>(zeros.size()));
  // Name list (version 1 layout): 64-byte NUL-padded entries.
  const std::uint64_t nameEntries = names_.size() + 1;
  const auto namelistLocation = static_cast<std::uint64_t>(file_.tellp());
  for (std::uint64_t i = 0; i < nameEntries; ++i) {
    std::array<char, 64> raw{};
    if (i < names_.size()) std::memcpy(raw.data(), names_[i].data(), std::min<std::size_t>(63, names_[i].size()));
    file_.write(raw.data(), raw.size());
  }
  // Header: magic, index location, index entries, namelist location, namelist entries,
  // schema version, file version, application[64], schema[64], reserved[80].
  std::array<char, 256> header{};
  const std::uint32_t schemaVersion = (1U << 16) | 4U, gsdVersion = 1U << 16;
  std::memcpy(header.data(), &kGsdMagic, 8);
  std::memcpy(header.data() + 8, &indexLocation, 8);
  std::memcpy(header.data() + 16, &indexEntries, 8);
  std::memcpy(header.data() + 24, &namelistLocation, 8);
  std::memcpy(header.data() + 32, &nameEntries, 8);
  std::memcpy(header.data() + 40, &schemaVersion, 4);
  std::memcpy(header.data() + 44, &gsdVersion, 4);
  const std::string application = "rheoband", schema = "hoomd";
  std::memcpy(header.data() + 48, application.data(), application.size());
  std::memcpy(header.data() + 112, schema.data(), schema.size());
  file_.seekp(0);
  file_.write(header.data(), header.size());
  file_.close();
  if (!file_) throw std::runtime_error(fmt::format("writing GSD file {} failed", path_));
}

}  // namespace rheoband::particle
