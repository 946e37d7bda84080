// The exported LAMMPS potential table against eq. (1) written out by hand, read back from the file
// an export writes and interpolated as `pair_style table linear` does (F/r and V linear in r^2
// between the nodes).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "coupling/lammps_export.hpp"
#include "coupling/scene.hpp"

namespace {

using rheoband::coupling::PotentialTable;

struct Analytic {
  double force, energy;
};

// eq. (1): V = (1 - x)^2 - 2u^2 for x < 1 + u, -(1 + 2u - x)^2 below the cutoff 1 + 2u.
Analytic eq1(double r, double d, double u) {
  const double x = r / d;
  if (x < 1 + u) return {2 * (1 - x) / d, (1 - x) * (1 - x) - 2 * u * u};
  if (x < 1 + 2 * u) return {-2 * (1 + 2 * u - x) / d, -(1 + 2 * u - x) * (1 + 2 * u - x)};
  return {0, 0};
}

// LAMMPS `pair_style table linear N` with the table's nodes: linear in r^2 between nodes, of F/r.
Analytic interpolate(const PotentialTable& t, double r) {
  const double rsq = r * r;
  const double inner2 = t.inner * t.inner, delta = (t.cutoff * t.cutoff - inner2) / (t.r.size() - 1);
  const auto i = static_cast<std::size_t>((rsq - inner2) / delta);
  const double fraction = (rsq - (inner2 + i * delta)) / delta;
  const double f0 = t.force[i] / t.r[i], f1 = t.force[i + 1] / t.r[i + 1];
  return {(f0 + fraction * (f1 - f0)) * r, t.energy[i] + fraction * (t.energy[i + 1] - t.energy[i])};
}

std::string exportTo(const std::string& name, double u) {
  const std::string dir =
      (std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(dir);
  auto scene = rheoband::coupling::Scene::fromString(
      "[system]\nn = 40\nphi = 0.8\nu = " + std::to_string(u) +
      "\nrelax_steps = 10\n[shear]\nrate = 0.01\ntransient_strain = 0.1\nmeasure_strain = 0.5\n");
  rheoband::coupling::writeLammpsExport(scene, dir, {});
  return dir;
}

void expectTablesMatchEq1(const std::string& dir, double u) {
  const auto tables = rheoband::coupling::readPotentialTables(dir + "/potential.table");
  ASSERT_EQ(tables.size(), 3u);
  const double diameters[3] = {1.0, 1.2, 1.4};
  for (int k = 0; k < 3; ++k) {
    const auto& t = tables[k];
    SCOPED_TRACE(t.name);
    const double d = diameters[k];
    EXPECT_NEAR(t.cutoff, d * (1 + 2 * u), 1e-15);
    EXPECT_EQ(t.r.size(), static_cast<std::size_t>(rheoband::coupling::kTablePoints));
    EXPECT_DOUBLE_EQ(t.force.back(), 0.0);
    EXPECT_DOUBLE_EQ(t.energy.back(), 0.0);
    // chosen separations: deep and shallow overlaps, the repulsive edge, the attractive well
    // (both sides of the kink at 1 + u, not on it), off the nodes
    for (double x : {0.1234567, 0.5, 0.8765, 0.97, 0.999, 1.0 + 0.3 * u, 1.0 + 0.8 * u, 1.0 + 1.25 * u,
                     1.0 + 1.9 * u}) {
      if (x >= 1 + 2 * u) continue;
      if (u > 0 && std::abs(x - (1 + u)) < 0.2 * u) continue;
      const double r = x * d;
      const Analytic exact = eq1(r, d, u), table = interpolate(t, r);
      EXPECT_NEAR(table.force, exact.force, 1e-6) << "x = " << x;
      EXPECT_NEAR(table.energy, exact.energy, 1e-6) << "x = " << x;
    }
    // every node holds the exact value
    for (std::size_t i = 0; i < t.r.size(); i += 997) {
      const Analytic exact = eq1(t.r[i], d, u);
      EXPECT_NEAR(t.force[i], exact.force, 1e-14 * (1 + std::abs(exact.force)));
      EXPECT_NEAR(t.energy[i], exact.energy, 1e-14);
    }
  }
}

TEST(LammpsExport, TableForcesAgreeWithEq1AtChosenSeparations) {
  const std::string dir = exportTo("rheoband_table_u", 0.1);
  expectTablesMatchEq1(dir, 0.1);
  std::filesystem::remove_all(dir);
}

TEST(LammpsExport, TableOfPureRepulsionEndsAtContact) {
  const std::string dir = exportTo("rheoband_table_u0", 0.0);
  expectTablesMatchEq1(dir, 0.0);
  std::filesystem::remove_all(dir);
}

TEST(LammpsExport, SceneItCannotExpressIsRefusedNamingTheKey) {
  auto scene = rheoband::coupling::Scene::fromString("[shear]\nrates = [0.01, 0.02]\n");
  try {
    rheoband::coupling::planLammpsExport(scene);
    FAIL() << "a list of rates was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("shear.rates"), std::string::npos) << e.what();
  }
  auto seeds = rheoband::coupling::Scene::fromString("[band]\nseeds = 3\n");
  EXPECT_THROW(rheoband::coupling::planLammpsExport(seeds), std::invalid_argument);
}

}  // namespace
