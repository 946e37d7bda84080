#include "particle/observables/lammps_dump_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace rheoband::particle {

namespace {

[[noreturn]] void fail(const std::string& path, std::size_t line, const std::string& what) {
  throw std::invalid_argument(fmt::format("LAMMPS dump {} line {}: {}", path, line, what));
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
  std::vector<LammpsFrame> frames;
  std::size_t frameNumber = 0;
  std::string s;
  while (r.next(s)) {
    if (s.find_first_not_of(" \t") == std::string::npos) continue;
    if (!startsWith(s, "ITEM: TIMESTEP")) fail(path, r.line, "expected 'ITEM: TIMESTEP', found '" + s + "'");
    LammpsFrame f;
    f.timestep = std::stoll(r.require("the timestep"));
    if (!startsWith(r.require("ITEM: NUMBER OF ATOMS"), "ITEM: NUMBER OF ATOMS"))
      fail(path, r.line, "expected 'ITEM: NUMBER OF ATOMS'");
    const long long atoms = std::stoll(r.require("the number of atoms"));
    if (atoms < 0) fail(path, r.line, fmt::format("number of atoms = {} is negative", atoms));
    const std::string bounds = r.require("ITEM: BOX BOUNDS");
    if (!startsWith(bounds, "ITEM: BOX BOUNDS")) fail(path, r.line, "expected 'ITEM: BOX BOUNDS'");
    const bool triclinic = bounds.find("xy") != std::string::npos;
    double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0}, tilt[3] = {0, 0, 0};
    for (int d = 0; d < 3; ++d) {
      std::istringstream b(r.require("box bounds"));
      b >> lo[d] >> hi[d];
      if (triclinic) b >> tilt[d];
      if (!b) fail(path, r.line, "box bounds line does not hold the expected numbers");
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
      while (h >> name) column[name] = c++;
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
      fail(path, r.line, "ATOMS columns '" + header.substr(11) +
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
      std::istringstream in(row);
      for (auto& x : v) in >> x;
      if (!in) fail(path, r.line, fmt::format("atom line has fewer than {} numbers", columns));
      const auto j = static_cast<std::size_t>(a);
      const int t = static_cast<int>(v[static_cast<std::size_t>(type.first)]);
      if (t != 1 && t != 2) fail(path, r.line, fmt::format("atom type = {} is not 1 (small) or 2 (large)", t));
      st.id[j] = static_cast<std::int32_t>(v[static_cast<std::size_t>(id.first)]);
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
