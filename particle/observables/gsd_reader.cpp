#include "particle/observables/gsd_reader.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>

#include <fmt/format.h>

#include "particle/observables/snapshot_export.hpp"
#include "particle/text_excerpt.hpp"

namespace rheoband::particle {

namespace {

// Positions and diameters may lie this many box lengths from the cell: farther is damage.
constexpr double kSaneBoxLengths = 1e6;

struct Entry {
  std::uint64_t frame, n;
  std::int64_t location;
  std::uint32_t m;
  std::uint16_t id;
  std::uint8_t type;
};

std::size_t typeSize(std::uint8_t t) {
  switch (t) {
    case 1: case 5: return 1;
    case 2: case 6: return 2;
    case 3: case 7: case 9: return 4;
    case 4: case 8: case 10: return 8;
    default: return 0;
  }
}

class GsdFile {
 public:
  explicit GsdFile(const std::string& path) : path_(path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::invalid_argument(fmt::format("GSD file '{}' is missing or unreadable", path));
    in.seekg(0, std::ios::end);
    const auto length = static_cast<std::streamoff>(in.tellg());
    if (length < 0) bad("cannot be read");
    bytes_.resize(static_cast<std::size_t>(length));
    in.seekg(0);
    in.read(bytes_.data(), static_cast<std::streamsize>(bytes_.size()));
    if (bytes_.size() < 256) bad("shorter than its 256-byte header");
    std::uint64_t magic = 0, indexLocation = 0, indexEntries = 0, namesLocation = 0, nameEntries = 0;
    std::uint32_t version = 0;
    get(0, magic);
    get(8, indexLocation);
    get(16, indexEntries);
    get(24, namesLocation);
    get(32, nameEntries);
    get(44, version);
    if (magic != 0x65DF65DF65DF65DFULL) bad("has no GSD magic number");
    if ((version >> 16) < 1 || (version >> 16) > 2) bad(fmt::format("has file layer version {}.{}; allowed 1.x, 2.x", version >> 16, version & 0xffff));
    // Names: NUL-separated (padded to 64 bytes in 1.x, packed in 2.x); empty strings are padding.
    // every offset and count is checked against the file before it is multiplied or added
    const std::uint64_t size = bytes_.size();
    if (namesLocation > size || nameEntries > (size - namesLocation) / 64) bad("has a name list past its end");
    const std::size_t nameBytes = static_cast<std::size_t>(nameEntries) * 64;
    std::string current;
    for (std::size_t i = 0; i < nameBytes; ++i) {
      const char c = bytes_[namesLocation + i];
      if (c != '\0') {
        current.push_back(c);
      } else if (!current.empty()) {
        names_.push_back(current);
        current.clear();
      }
    }
    if (indexLocation > size || indexEntries > (size - indexLocation) / 32) bad("has an index past its end");
    for (std::uint64_t i = 0; i < indexEntries; ++i) {
      Entry e{};
      const std::size_t at = indexLocation + 32 * i;
      get(at, e.frame);
      get(at + 8, e.n);
      get(at + 16, e.location);
      get(at + 24, e.m);
      get(at + 28, e.id);
      get(at + 30, e.type);
      if (e.location == 0) break;
      if (e.id >= names_.size() || typeSize(e.type) == 0) bad("has a corrupt index entry");
      // a frame holds at least one chunk, so frame numbers stay below the index's length
      if (e.frame >= indexEntries) {
        bad(fmt::format("has an index entry of frame {} beyond its {} entries", e.frame, indexEntries));
      }
      if (e.location < 0 || static_cast<std::uint64_t>(e.location) > size ||
          (e.m != 0 && e.n > (size - static_cast<std::uint64_t>(e.location)) / typeSize(e.type) / e.m)) {
        bad("has a chunk past its end");
      }
      chunks_[{e.frame, names_[e.id]}] = e;
      frames_ = std::max<std::uint64_t>(frames_, e.frame + 1);
    }
  }
  std::uint64_t frames() const { return frames_; }

  // Chunk `name` of `frame` (or of frame 0) converted to doubles; empty if absent everywhere.
  std::vector<double> read(std::uint64_t frame, const std::string& name, std::uint32_t& m) const {
    auto it = chunks_.find({frame, name});
    if (it == chunks_.end()) it = chunks_.find({0, name});
    if (it == chunks_.end()) return {};
    const Entry& e = it->second;
    // the constructor checked location + n m size against the file
    const std::size_t size = typeSize(e.type), count = static_cast<std::size_t>(e.n) * e.m;
    std::vector<double> out(count);
    const char* p = bytes_.data() + e.location;
    for (std::size_t i = 0; i < count; ++i, p += size) {
      switch (e.type) {
        case 1: out[i] = static_cast<double>(*reinterpret_cast<const std::uint8_t*>(p)); break;
        case 5: out[i] = static_cast<double>(*reinterpret_cast<const std::int8_t*>(p)); break;
        case 2: { std::uint16_t v; std::memcpy(&v, p, 2); out[i] = v; break; }
        case 6: { std::int16_t v; std::memcpy(&v, p, 2); out[i] = v; break; }
        case 3: { std::uint32_t v; std::memcpy(&v, p, 4); out[i] = v; break; }
        case 7: { std::int32_t v; std::memcpy(&v, p, 4); out[i] = v; break; }
        case 4: { std::uint64_t v; std::memcpy(&v, p, 8); out[i] = static_cast<double>(v); break; }
        case 8: { std::int64_t v; std::memcpy(&v, p, 8); out[i] = static_cast<double>(v); break; }
        case 9: { float v; std::memcpy(&v, p, 4); out[i] = v; break; }
        default: { double v; std::memcpy(&v, p, 8); out[i] = v; break; }
      }
    }
    m = e.m;
    return out;
  }
  [[noreturn]] void bad(const std::string& what) const {
    throw std::invalid_argument(printableText(fmt::format("GSD file '{}' {}", path_, what)));
  }

 private:
  template <class T>
  void get(std::size_t at, T& v) const {
    std::memcpy(&v, bytes_.data() + at, sizeof v);
  }
  std::string path_;
  std::vector<char> bytes_;
  std::vector<std::string> names_;
  std::map<std::pair<std::uint64_t, std::string>, Entry> chunks_;
  std::uint64_t frames_ = 0;
};

}  // namespace

std::vector<LammpsFrame> readGsd(const std::string& path, const LammpsReadOptions& options) {
  if (options.every == 0)
    throw std::invalid_argument("GSD read option every = 0 is outside the allowed range [1, inf)");
  const GsdFile file(path);
  std::vector<LammpsFrame> frames;
  for (std::uint64_t f = 0; f < file.frames(); f += options.every) {
    std::uint32_t m = 0;
    const auto box = file.read(f, "configuration/box", m);
    if (box.size() != 6) file.bad(fmt::format("frame {} has no configuration/box", f));
    const double length = box[0];
    if (!(length > 0.0) || std::abs(box[1] - length) > 1e-6 * length)
      file.bad(fmt::format("frame {} has Lx = {} and Ly = {}; the Lees-Edwards cell must be square", f, box[0], box[1]));
    const auto nChunk = file.read(f, "particles/N", m);
    if (!nChunk.empty() && !(nChunk[0] >= 0.0 && nChunk[0] <= 2147483647.0))
      file.bad(fmt::format("frame {} has particles/N = {}; allowed [0, 2147483647]", f, nChunk[0]));
    const auto n = nChunk.empty() ? std::size_t{0} : static_cast<std::size_t>(nChunk[0]);
    const auto pos = file.read(f, "particles/position", m);
    if (pos.size() != 3 * n || m != 3) file.bad(fmt::format("frame {} has no particles/position for N = {}", f, n));
    const auto typeId = file.read(f, "particles/typeid", m);
    const auto diameter = file.read(f, "particles/diameter", m);
    const auto velocity = file.read(f, "particles/velocity", m);
    const auto step = file.read(f, "configuration/step", m);
    LammpsFrame out;
    if (!step.empty() && !(step[0] >= 0.0 && step[0] <= 9e18))
      file.bad(fmt::format("frame {} has configuration/step = {}; allowed [0, 9e18]", f, step[0]));
    bool finiteBox = std::abs(box[3]) <= 1e6;  // the tilt factor xy
    for (const double v : box) finiteBox = finiteBox && std::isfinite(v);
    if (!finiteBox) file.bad(fmt::format("frame {} has a configuration/box that is not finite (or a tilt beyond 1e6)", f));
    out.timestep = step.empty() ? 0 : static_cast<long long>(step[0]);
    out.tiltXy = TiltConversion::lammpsFromGsd(box[3], length);
    out.box = LeesEdwardsBox(length);
    out.box.setStrain(out.tiltXy / length);
    ParticleState& s = out.state;
    s.resize(n);
    const double sane = kSaneBoxLengths * length;
    for (std::size_t j = 0; j < n; ++j) {
      if (!(std::abs(pos[3 * j]) <= sane && std::abs(pos[3 * j + 1]) <= sane)) {
        file.bad(fmt::format("frame {} particle {} has the position ({}, {}): not finite numbers within "
                             "{:g} (1e6 box lengths)", f, j, pos[3 * j], pos[3 * j + 1], sane));
      }
      const double x = pos[3 * j] + 0.5 * length, y = pos[3 * j + 1] + 0.5 * length;
      const double periods = std::floor(y / length);
      double fx = x - periods * out.tiltXy, fy = y - periods * length;
      fx -= length * std::floor(fx / length);
      if (fx >= length) fx -= length;
      if (fy >= length) fy -= length;
      s.x[j] = fx;
      s.y[j] = fy;
      const double type = typeId.size() == n ? typeId[j] : 0.0;
      if (type != 0.0 && type != 1.0) file.bad(fmt::format("particle {} has typeid = {}; allowed 0 (small), 1 (large)", j, type));
      const int t = static_cast<int>(type);
      s.species[j] = static_cast<std::uint8_t>(t);
      s.diameter[j] = diameter.size() == n ? diameter[j] : 1.0;
      if (!(s.diameter[j] > 0.0 && s.diameter[j] <= sane))
        file.bad(fmt::format("frame {} particle {} has diameter = {}; allowed (0, {:g}]", f, j, s.diameter[j], sane));
      if (velocity.size() == 3 * n) {
        s.vx[j] = velocity[3 * j];
        s.vy[j] = velocity[3 * j + 1];
        if (!std::isfinite(s.vx[j]) || !std::isfinite(s.vy[j]))
          file.bad(fmt::format("frame {} particle {} has a non-finite velocity", f, j));
      }
      s.id[j] = static_cast<std::int32_t>(j);  // GSD keeps particles in a fixed order
    }
    frames.push_back(std::move(out));
    if (options.maxFrames > 0 && frames.size() >= options.maxFrames) break;
  }
  if (frames.empty()) throw std::invalid_argument(fmt::format("GSD file '{}' holds no frame", path));
  return frames;
}

}  // namespace rheoband::particle
