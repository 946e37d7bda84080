#include "particle/observables/lammps_dump_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include <charconv>
#include <filesystem>

#include <fmt/format.h>

#include "particle/text_excerpt.hpp"

namespace rheoband::particle {

namespace {

[[noreturn]] void fail(const std::string& path, std::size_t line, const std::string& what) {
  throw std::invalid_argument(printableText(fmt::format("LAMMPS dump {} line {}: {}", path, line, what)));
}

// Positions, image shifts and the box may lie this many box lengths from the cell: farther is no
// trajectory of a sheared cell but damage (1e300, an overflowed counter).
constexpr double kSaneBoxLengths = 1e6;
constexpr double kSaneBox = 1e12;  // |bound| of the box

// The whole line as an integer in [lo, hi], or a one-line refusal quoting an excerpt of it.
long long integerField(const std::string& text, const char* what, long long lo, long long hi,
                       const std::string& path, std::size_t line) {
  const auto begin = text.find_first_not_of(" \t");
  const auto end = text.find_last_not_of(" \t");
  long long value = 0;
  if (begin != std::string::npos) {
    const char* first = text.data() + begin;
    const char* last = text.data() + end + 1;
    const auto [ptr, ec] = std::from_chars(first, last, value);
    if (ec == std::errc() && ptr == last && value >= lo && value <= hi) return value;
  }
  fail(path, line, fmt::format("{} = '{}' is not an integer in [{}, {}]", what, excerpt(text), lo, hi));
}

struct Reader {
  std::ifstream in;
  std::string path;
  std::size_t line = 0;
  bool next(std::string& s) {
    if (!std::getline(in, s)) return false;
    ++line;
    if (!s.empty() && s.back() == '\r') s.pop_back();
    return true;
  }
  std::string require(const char* what) {
    std::string s;
    if (!next(s)) fail(path, line, fmt::format("file ends where {} was expected", what));
    return s;
  }
};

// The first v.size() whitespace-separated numbers of `line` (nan and inf are numbers here, for
// the range check to refuse them by name); false if there are fewer.
bool parseNumbers(const std::string& line, std::vector<double>& v) {
  const char* p = line.data();
  const char* end = p + line.size();
  for (auto& x : v) {
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
    const char* token = p;
    while (p < end && *p != ' ' && *p != '\t') ++p;
    if (token < p && *token == '+' && p - token > 1 && token[1] != '-') ++token;  // from_chars takes no '+'
    if (token == p) return false;
    const auto [last, ec] = std::from_chars(token, p, x);
    if (ec != std::errc() || last != p) return false;
  }
  return true;
}

bool startsWith(const std::string& s, const std::string& prefix) {
  return s.compare(0, prefix.size(), prefix) == 0;
}

}  // namespace

std::vector<LammpsFrame> readLammpsDump(const std::string& path, const LammpsReadOptions& options) {
  if (options.every == 0)
    throw std::invalid_argument("LAMMPS dump option every = 0 is outside the allowed range [1, inf)");
  Reader r;
  r.path = path;
  r.in.open(path);
  if (!r.in) throw std::invalid_argument(fmt::format("LAMMPS dump '{}' is missing or unreadable", path));
  std::error_code sizeError;
  const auto fileBytes = static_cast<long long>(std::filesystem::file_size(path, sizeError));
  std::vector<LammpsFrame> frames;
  std::size_t frameNumber = 0;
  std::string s;
  while (r.next(s)) {
    if (s.find_first_not_of(" \t") == std::string::npos) continue;
    if (!startsWith(s, "ITEM: TIMESTEP")) fail(path, r.line, "expected 'ITEM: TIMESTEP', found '" + excerpt(s) + "'");
    LammpsFrame f;
    f.timestep = integerField(r.require("the timestep"), "the timestep", 0,
                              std::numeric_limits<long long>::max(), path, r.line);
    if (!startsWith(r.require("ITEM: NUMBER OF ATOMS"), "ITEM: NUMBER OF ATOMS"))
      fail(path, r.line, "expected 'ITEM: NUMBER OF ATOMS'");
    // an atom line holds at least four columns of two bytes (a digit and a separator): the
    // file's size bounds the count before anything is allocated
    const long long atoms = integerField(r.require("the number of atoms"), "NUMBER OF ATOMS", 0,
                                         std::numeric_limits<std::int32_t>::max(), path, r.line);
    if (!sizeError && atoms > fileBytes / 8) {
      fail(path, r.line, fmt::format("NUMBER OF ATOMS = {} is more than the file's {} bytes can hold",
                                     atoms, fileBytes));
    }
    const std::string bounds = r.require("ITEM: BOX BOUNDS");
    if (!startsWith(bounds, "ITEM: BOX BOUNDS")) fail(path, r.line, "expected 'ITEM: BOX BOUNDS'");
    const bool triclinic = bounds.find("xy") != std::string::npos;
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, tilt[3] = {0, 0, 0};
    for (int d = 0; d < 3; ++d) {
      std::istringstream b(r.require("box bounds"));
      b >> lo[d] >> hi[d];
      if (triclinic) b >> tilt[d];
      if (!b) fail(path, r.line, "box bounds line does not hold the expected numbers");
      for (const double bound : {lo[d], hi[d], tilt[d]}) {
        if (!(std::abs(bound) <= kSaneBox)) {
          fail(path, r.line, fmt::format("box bound {} is not a finite number within 1e12", bound));
        }
      }
    }
    const double xy = tilt[0], xz = tilt[1], yz = tilt[2];
    if (triclinic) {
      // Dumps hold the bounding box of the tilted cell; recover the cell itself.
      lo[0] -= std::min({0.0, xy, xz, xy + xz});
      hi[0] -= std::max({0.0, xy, xz, xy + xz});
      lo[1] -= std::min(0.0, yz);
      hi[1] -= std::max(0.0, yz);
    }
    const double lx = hi[0] - lo[0], ly = hi[1] - lo[1];
    if (!(lx > 0.0) || std::abs(lx - ly) > 1e-9 * lx)
      fail(path, r.line, fmt::format("box Lx = {} and Ly = {} differ; the Lees-Edwards cell must be square", lx, ly));
    // Ly comes straight from the y bounds; Lx passes through the tilt arithmetic and picks up
    // rounding that would differ from frame to frame.
    const double length = ly;
    f.tiltXy = xy;
    f.box = LeesEdwardsBox(length);
    f.box.setStrain(xy / length);

    const std::string header = r.require("ITEM: ATOMS");
    if (!startsWith(header, "ITEM: ATOMS")) fail(path, r.line, "expected 'ITEM: ATOMS'");
    std::map<std::string, int> column;
    {
      std::istringstream h(header.substr(11));
      std::string name;
      int c = 0;
      while (h >> name) {
        if (!column.emplace(name, c++).second) {
          fail(path, r.line, fmt::format("ATOMS column '{}' appears twice", excerpt(name)));
        }
      }
    }
    auto find = [&](std::initializer_list<const char*> names) {
      for (const char* n : names)
        if (auto it = column.find(n); it != column.end()) return std::pair<int, std::string>(it->second, n);
      return std::pair<int, std::string>(-1, "");
    };
    const auto id = find({"id"}), type = find({"type"});
    const auto px = find({"x", "xu", "xs", "xsu"}), py = find({"y", "yu", "ys", "ysu"});
    const auto vx = find({"vx"}), vy = find({"vy"});
    const auto ix = find({"ix"}), iy = find({"iy"});
    const auto radius = find({"radius"}), diameter = find({"diameter"});
    if (id.first < 0 || type.first < 0 || px.first < 0 || py.first < 0 ||
        (radius.first < 0 && diameter.first < 0))
      fail(path, r.line, "ATOMS columns '" + excerpt(header.substr(11)) +
                              "' lack one of: id, type, x y (or xu yu, xs ys), radius or diameter");
    const bool scaled = px.second[1] == 's';
    const bool unwrapped = px.second == "xu" || px.second == "xsu";
    const std::size_t columns = column.size();

    f.unwrapped = unwrapped || (ix.first >= 0 && iy.first >= 0);
    const bool keep = frameNumber % options.every == 0;
    ++frameNumber;
    ParticleState& st = f.state;
    if (keep) st.resize(static_cast<std::size_t>(atoms));
    std::vector<double> v(columns);
    for (long long a = 0; a < atoms; ++a) {
      const std::string row = r.require("an atom line");
      if (!keep) continue;
      if (!parseNumbers(row, v)) {
        fail(path, r.line, fmt::format("atom line '{}' does not start with {} numbers", excerpt(row), columns));
      }
      const auto j = static_cast<std::size_t>(a);
      const double typeValue = v[static_cast<std::size_t>(type.first)];
      if (typeValue != 1.0 && typeValue != 2.0)
        fail(path, r.line, fmt::format("atom type = {} is not 1 (small) or 2 (large)", typeValue));
      const int t = static_cast<int>(typeValue);
      const double idValue = v[static_cast<std::size_t>(id.first)];
      if (!(idValue >= 0.0 && idValue <= 2147483647.0) || idValue != std::floor(idValue))
        fail(path, r.line, fmt::format("atom id = {} is not an integer in [0, 2147483647]", idValue));
      for (std::size_t c = 0; c < columns; ++c) {
        const double limit = kSaneBoxLengths * length;
        if (!(std::abs(v[c]) <= limit)) {
          fail(path, r.line, fmt::format("atom column {} = {} is not a finite number within {:g} "
                                         "(1e6 box lengths)", c + 1, v[c], limit));
        }
      }
      st.id[j] = static_cast<std::int32_t>(idValue);
      st.species[j] = static_cast<std::uint8_t>(t - 1);
      double x = v[static_cast<std::size_t>(px.first)], y = v[static_cast<std::size_t>(py.first)];
      if (scaled) {
        const double sx = x, sy = y;
        x = lo[0] + sx * length + sy * xy;
        y = lo[1] + sy * length;
      }
      x -= lo[0];
      y -= lo[1];
      double ux = 0.0, uy = 0.0;  // image shifts already in the column values
      if (!unwrapped && ix.first >= 0 && iy.first >= 0) {
        const double nx = v[static_cast<std::size_t>(ix.first)], ny = v[static_cast<std::size_t>(iy.first)];
        ux = nx * length + ny * xy;
        uy = ny * length;
      }
      // Fold with the Lees-Edwards rule: one period up in y is shifted by the tilt in x.
      const double ny = std::floor(y / length);
      double fx = x - ny * xy, fy = y - ny * length;
      fx -= length * std::floor(fx / length);
      if (fy >= length) fy -= length;
      if (fx >= length) fx -= length;
      st.x[j] = fx;
      st.y[j] = fy;
      st.unwrapX[j] = ux + x - fx;
      st.unwrapY[j] = uy + y - fy;
      if (vx.first >= 0) st.vx[j] = v[static_cast<std::size_t>(vx.first)] - ny * options.rate * length;
      if (vy.first >= 0) st.vy[j] = v[static_cast<std::size_t>(vy.first)];
      st.diameter[j] = radius.first >= 0 ? 2.0 * v[static_cast<std::size_t>(radius.first)]
                                         : v[static_cast<std::size_t>(diameter.first)];
      if (!(st.diameter[j] > 0.0)) {
        fail(path, r.line, fmt::format("atom diameter = {} is not positive", st.diameter[j]));
      }
    }
    if (keep) {
      frames.push_back(std::move(f));
      if (options.maxFrames > 0 && frames.size() >= options.maxFrames) break;
    }
  }
  if (frames.empty()) throw std::invalid_argument(fmt::format("LAMMPS dump '{}' holds no frame", path));
  return frames;
}

}  // namespace rheoband::particle
