// Cavities: an empty cell is all cavity; a square packing of touching disks has none (its holes
// are narrower than the probe); around a lone disk the cavity is everything outside it, which on
// the lattice is bracketed exactly by two point counts done here by brute force through the
// Lees-Edwards minimum image, also for a disk across the y boundary of a sheared cell.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "particle/observables/cavity_profile.hpp"

namespace rheoband::particle {
namespace {

ParticleState disks(const std::vector<double>& x, const std::vector<double>& y, double diameter) {
  ParticleState s;
  s.resize(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    s.x[k] = x[k];
    s.y[k] = y[k];
    s.diameter[k] = diameter;
    s.id[k] = static_cast<std::int32_t>(k);
  }
  return s;
}

TEST(CavityProfile, AnEmptyCellIsAllCavity) {
  CavityProfile cavities({8, 0.5, 0.25});
  const CavitySample s = cavities.sample(ParticleState{}, LeesEdwardsBox(10.0));
  EXPECT_EQ(s.total, 1.0);
  for (double f : s.fraction) EXPECT_EQ(f, 1.0);
}

TEST(CavityProfile, TouchingSquarePackingHasNoCavityForProbesWiderThanItsHoles) {
  // unit disks on a unit square lattice: the holes' points lie within sqrt(2)/2 of a centre,
  // closer than 0.5 + probe for any probe above 0.2072
  std::vector<double> x, y;
  for (int r = 0; r < 12; ++r)
    for (int c = 0; c < 12; ++c) {
      x.push_back(c + 0.5);
      y.push_back(r + 0.5);
    }
  LeesEdwardsBox box(12.0);
  box.setStrain(0.25);  // the offset 3 maps the lattice onto itself across the y boundary
  for (double probe : {0.25, 0.5, 1.0}) {
    const CavitySample s = CavityProfile({6, probe, 0.05}).sample(disks(x, y, 1.0), box);
    EXPECT_EQ(s.total, 0.0) << "probe " << probe;
    for (double f : s.fraction) EXPECT_EQ(f, 0.0) << "probe " << probe;
  }
}

// Points of the lattice farther than r from the disk centre, through the minimum image.
struct Counts {
  std::vector<double> outsideDisk, outsideShell, rowPoints;  // per bin
};

Counts bruteForce(const LeesEdwardsBox& box, double h, int bins, double cx, double cy, double radius,
                  double shell) {
  const auto m = static_cast<std::size_t>(std::llround(box.length() / h));
  Counts c{std::vector<double>(bins, 0.0), std::vector<double>(bins, 0.0), std::vector<double>(bins, 0.0)};
  for (std::size_t j = 0; j < m; ++j) {
    const double qy = (static_cast<double>(j) + 0.5) * h;
    auto b = static_cast<std::size_t>(qy / box.length() * bins);
    if (b >= static_cast<std::size_t>(bins)) b = bins - 1;
    for (std::size_t i = 0; i < m; ++i) {
      const double qx = (static_cast<double>(i) + 0.5) * h;
      const MinimumImage d = box.minimumImage(qx - cx, qy - cy);
      const double r = std::hypot(d.dx, d.dy);
      c.rowPoints[b] += 1.0;
      if (r >= radius) c.outsideDisk[b] += 1.0;
      if (r >= radius + shell) c.outsideShell[b] += 1.0;
    }
  }
  return c;
}

void expectBracketed(double cx, double cy, double strain) {
  const double length = 16.0, diameter = 2.0, probe = 0.5;
  const int bins = 16;
  LeesEdwardsBox box(length);
  box.setStrain(strain);
  const CavitySample s = CavityProfile({bins, probe, 0.05}).sample(disks({cx}, {cy}, diameter), box);
  // a lattice point inside the disk is never in a cavity; one at least sqrt(2) h outside it
  // always is (an accessible lattice point lies within the probe radius of it)
  const Counts c = bruteForce(box, s.latticeSpacing, bins, cx, cy, 0.5 * diameter, std::sqrt(2.0) * s.latticeSpacing);
  double lower = 0.0, upper = 0.0, points = 0.0;
  for (int b = 0; b < bins; ++b) {
    const double hits = s.fraction[b] * c.rowPoints[b];
    EXPECT_LE(hits, c.outsideDisk[b] + 1e-9) << "bin " << b;
    EXPECT_GE(hits, c.outsideShell[b] - 1e-9) << "bin " << b;
    if (c.outsideShell[b] == c.rowPoints[b]) {
      EXPECT_EQ(s.fraction[b], 1.0) << "bin " << b;
    }
    lower += c.outsideShell[b];
    upper += c.outsideDisk[b];
    points += c.rowPoints[b];
  }
  EXPECT_LE(s.total * points, upper + 1e-9);
  EXPECT_GE(s.total * points, lower - 1e-9);
  EXPECT_LT(lower, upper);  // the bracket is a real test: the shell holds lattice points
}

TEST(CavityProfile, ALoneDiskLeavesEverythingOutsideItAsCavity) { expectBracketed(7.3, 8.1, 0.0); }

TEST(CavityProfile, ADiskAcrossTheShearedBoundaryIsSeenThroughItsImage) {
  expectBracketed(15.6, 15.7, 0.3718);  // near the corner: x and y images, offset 5.95
  expectBracketed(0.4, 0.2, -1.234);
}

TEST(CavityProfile, RejectsNonPositiveOptions) {
  EXPECT_THROW(CavityProfile({0, 0.5, 0.1}), std::invalid_argument);
  EXPECT_THROW(CavityProfile({4, 0.0, 0.1}), std::invalid_argument);
  EXPECT_THROW(CavityProfile({4, 0.5, -1.0}), std::invalid_argument);
}

}  // namespace
}  // namespace rheoband::particle
