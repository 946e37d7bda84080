#include "particle/observables/cavity_profile.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace rheoband::particle {

namespace {

// The lattice of the cell: M x M points at ((i + 1/2) h, (j + 1/2) h), row-major in j.
struct Lattice {
  std::size_t m = 0;
  double h = 0.0, length = 0.0, offset = 0.0;  // offset: the wrapped Lees-Edwards image shift

  // Calls mark(k) for every lattice point k closer to (cx, cy) than `radius` (or at `radius`
  // when `inclusive`), through the Lees-Edwards images: a point of row j seen from a centre
  // below the cell is its image one period down, at x - offset.
  template <typename Mark>
  void stamp(double cx, double cy, double radius, bool inclusive, Mark&& mark) const {
    const auto mi = static_cast<long long>(m);
    const long long j0 = static_cast<long long>(std::floor((cy - radius) / h - 0.5));
    const long long j1 = static_cast<long long>(std::ceil((cy + radius) / h - 0.5));
    const double r2 = radius * radius;
    for (long long j = j0; j <= j1; ++j) {
      const double dy = (static_cast<double>(j) + 0.5) * h - cy;  // unwrapped row
      const double rest = r2 - dy * dy;
      if (rest < 0.0) continue;
      long long row = j;
      double t = 0.0;  // a point of the row lies, as seen from the centre, at (c + 1/2) h + t
      if (row < 0) {
        row += mi;  // the point's image one period down, at x - offset
        t = -offset;
      } else if (row >= mi) {
        row -= mi;  // the point's image one period up, at x + offset
        t = offset;
      }
      if (row < 0 || row >= mi) continue;  // radius beyond a period: refused by sample()
      const double w = std::sqrt(rest);
      const long long c0 = static_cast<long long>(std::floor((cx - w - t) / h - 0.5));
      const long long c1 = static_cast<long long>(std::ceil((cx + w - t) / h - 0.5));
      for (long long c = c0; c <= c1; ++c) {
        const double dx = (static_cast<double>(c) + 0.5) * h + t - cx;
        const double d2 = dx * dx + dy * dy;
        if (inclusive ? d2 > r2 : d2 >= r2) continue;
        long long col = c % mi;
        if (col < 0) col += mi;
        mark(static_cast<std::size_t>(row) * m + static_cast<std::size_t>(col));
      }
    }
  }
};

}  // namespace

CavityProfile::CavityProfile(CavityOptions options) : options_(options) {
  if (options_.bins < 1)
    throw std::invalid_argument("cavity bins = " + std::to_string(options_.bins) +
                                " is outside the allowed range [1, inf)");
  if (!(options_.probeRadius > 0.0) || !std::isfinite(options_.probeRadius))
    throw std::invalid_argument("cavity probe radius = " + std::to_string(options_.probeRadius) +
                                " is outside the allowed range (0, inf)");
  if (!(options_.spacing > 0.0) || !std::isfinite(options_.spacing))
    throw std::invalid_argument("cavity lattice spacing = " + std::to_string(options_.spacing) +
                                " is outside the allowed range (0, inf)");
}

CavitySample CavityProfile::sample(const ParticleState& state, const LeesEdwardsBox& box) const {
  const double length = box.length();
  const double maxRadius = 0.5 * length;
  for (std::size_t k = 0; k < state.size(); ++k) {
    if (0.5 * state.diameter[k] + options_.probeRadius >= maxRadius)
      throw std::invalid_argument("cavity probe radius + particle radius reaches half the cell (" +
                                  std::to_string(length) + ")");
  }
  Lattice lat;
  lat.m = static_cast<std::size_t>(std::ceil(length / options_.spacing));
  if (lat.m < 2) lat.m = 2;
  lat.h = length / static_cast<double>(lat.m);
  lat.offset = box.wrappedOffset();
  lat.length = length;
  const std::size_t points = lat.m * lat.m;
  std::vector<std::uint8_t> blocked(points, 0), cavity(points, 0);
  for (std::size_t k = 0; k < state.size(); ++k) {
    lat.stamp(state.x[k], state.y[k], 0.5 * state.diameter[k] + options_.probeRadius, false,
              [&](std::size_t p) { blocked[p] = 1; });
  }
  for (std::size_t j = 0; j < lat.m; ++j) {
    for (std::size_t i = 0; i < lat.m; ++i) {
      if (blocked[j * lat.m + i]) continue;
      lat.stamp((static_cast<double>(i) + 0.5) * lat.h, (static_cast<double>(j) + 0.5) * lat.h,
                options_.probeRadius, true, [&](std::size_t p) { cavity[p] = 1; });
    }
  }
  const auto bins = static_cast<std::size_t>(options_.bins);
  std::vector<double> count(bins, 0.0), hits(bins, 0.0);
  double totalHits = 0.0;
  for (std::size_t j = 0; j < lat.m; ++j) {
    auto b = static_cast<std::size_t>((static_cast<double>(j) + 0.5) * lat.h / length *
                                      static_cast<double>(bins));
    if (b >= bins) b = bins - 1;
    double rowHits = 0.0;
    for (std::size_t i = 0; i < lat.m; ++i) rowHits += cavity[j * lat.m + i];
    count[b] += static_cast<double>(lat.m);
    hits[b] += rowHits;
    totalHits += rowHits;
  }
  CavitySample s;
  s.fraction.assign(bins, 0.0);
  for (std::size_t b = 0; b < bins; ++b) s.fraction[b] = count[b] > 0.0 ? hits[b] / count[b] : 0.0;
  s.total = totalHits / static_cast<double>(points);
  s.latticeSpacing = lat.h;
  return s;
}

}  // namespace rheoband::particle
