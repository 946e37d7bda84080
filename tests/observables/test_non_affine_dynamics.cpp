// Non-affine MSD and D_y on synthetic trajectories with known answers, crossing the
// Lees-Edwards boundary (the state is built the way the engine stores it: wrapped positions,
// lab-frame velocities, unwrapping shifts, shuffled array order).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "particle/observables/lammps_dump_reader.hpp"
#include "particle/observables/non_affine_dynamics.hpp"

namespace rheoband::particle {
namespace {

// Unwrapped positions (X, Y) -> the engine's data model at box strain `box.strain()`.
ParticleState wrap(const std::vector<double>& X, const std::vector<double>& Y,
                   const std::vector<double>& ux, const std::vector<double>& uy,
                   const LeesEdwardsBox& box, double rate, std::mt19937_64& rng) {
  const double length = box.length();
  const std::size_t n = X.size();
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  ParticleState s;
  s.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const std::size_t p = order[j];
    const double periods = std::floor(Y[p] / length);
    const double y = Y[p] - periods * length;
    double x = X[p] - periods * box.offset();  // an image a period up is shifted by the offset
    x -= length * std::floor(x / length);
    s.x[j] = x;
    s.y[j] = y;
    s.unwrapX[j] = X[p] - x;
    s.unwrapY[j] = Y[p] - y;
    s.vx[j] = ux[p] + rate * (y - 0.5 * length);  // lab frame: streaming plus non-affine
    s.vy[j] = uy[p];
    s.diameter[j] = 1.0;
    s.id[j] = static_cast<std::int32_t>(p);
  }
  return s;
}

TEST(NonAffineDynamics, BallisticMotionGivesQuadraticMsdAndTheVelocitySquares) {
  const std::size_t n = 300;
  const double length = 20.0, rate = 0.01, dt = 0.5;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, length);
  std::vector<double> x0(n), y0(n), ux(n), uy(n), X(n), Y(n);
  double ux2 = 0.0, uy2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    x0[i] = pos(rng);
    y0[i] = pos(rng);
    ux[i] = u(rng);
    uy[i] = u(rng);
    ux2 += ux[i] * ux[i] / static_cast<double>(n);
    uy2 += uy[i] * uy[i] / static_cast<double>(n);
  }
  NonAffineOptions o;
  o.rate = rate;
  NonAffineDynamics dyn(o);
  o.originEvery = 5;  // origins at samples 0, 5, ..., 40: every origin sees the same u^2 t^2
  NonAffineDynamics multi(o);
  LeesEdwardsBox box(length);
  bool crossed = false;
  for (int step = 0; step <= 40; ++step) {
    const double t = step * dt;
    box.setStrain(rate * t);
    for (std::size_t i = 0; i < n; ++i) {
      // affine drift integral of rate (Y - L/2) with Y linear in t: exact closed form
      Y[i] = y0[i] + uy[i] * t;
      X[i] = x0[i] + ux[i] * t + rate * ((y0[i] - 0.5 * length) * t + 0.5 * uy[i] * t * t);
    }
    const ParticleState s = wrap(X, Y, ux, uy, box, rate, rng);
    crossed = crossed || std::any_of(s.unwrapY.begin(), s.unwrapY.end(), [](double v) { return v != 0.0; });
    dyn.sample(s, box, t);
    multi.sample(s, box, t);
  }
  ASSERT_TRUE(crossed);
  const auto r = dyn.result();
  ASSERT_EQ(r.lag.size(), 41u);
  for (std::size_t k = 0; k < r.lag.size(); ++k) {
    const double t2 = r.lag[k] * r.lag[k];
    EXPECT_NEAR(r.msdX[k], ux2 * t2, 1e-9 * (1.0 + ux2 * t2));
    EXPECT_NEAR(r.msdY[k], uy2 * t2, 1e-9 * (1.0 + uy2 * t2));
  }
  const auto m = multi.result();
  ASSERT_EQ(m.lag.size(), 41u);
  for (std::size_t k = 0; k < m.lag.size(); ++k) {
    const double t2 = m.lag[k] * m.lag[k];
    EXPECT_NEAR(m.lag[k], static_cast<double>(k) * dt, 1e-12);
    EXPECT_DOUBLE_EQ(m.origins[k], std::floor((40.0 - static_cast<double>(k)) / 5.0) + 1.0);
    EXPECT_NEAR(m.msdX[k], ux2 * t2, 1e-9 * (1.0 + ux2 * t2));
    EXPECT_NEAR(m.msdY[k], uy2 * t2, 1e-9 * (1.0 + uy2 * t2));
  }
  EXPECT_NEAR(r.meanSquareVx.mean, ux2, 1e-12);
  EXPECT_NEAR(r.meanSquareVy.mean, uy2, 1e-12);
}

TEST(NonAffineDynamics, DiffusionGivesTheMsdOfTheIncrementsAndDyWithinItsError) {
  const std::size_t n = 2000;
  const double length = 20.0, rate = 0.05, dt = 1.0, diffusion = 0.05;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> pos(0.0, length);
  std::normal_distribution<double> kick(0.0, std::sqrt(2.0 * diffusion * dt));
  std::vector<double> X(n), Y(n), dx(n, 0.0), dy(n, 0.0), ux(n, 0.0), uy(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    X[i] = pos(rng);
    Y[i] = pos(rng);
  }
  NonAffineOptions o;
  o.rate = rate;
  NonAffineDynamics dyn(o);
  o.originEvery = 10;
  NonAffineDynamics multi(o);
  LeesEdwardsBox box(length);
  std::vector<double> expectX, expectY;
  std::vector<std::vector<double>> historyX, historyY;  // summed increments at every sample
  bool crossed = false;
  for (int step = 0; step <= 200; ++step) {
    const double t = step * dt;
    if (step > 0) {
      for (std::size_t i = 0; i < n; ++i) {
        const double kx = kick(rng), ky = kick(rng);
        const double yOld = Y[i];
        Y[i] += ky;
        // the affine part between samples with Y linear in between: trapezoid is exact
        X[i] += kx + rate * dt * (0.5 * (yOld + Y[i]) - 0.5 * length);
        dx[i] += kx;
        dy[i] += ky;
        ux[i] = kx / dt;
        uy[i] = ky / dt;
      }
    }
    box.setStrain(rate * t);
    const ParticleState s = wrap(X, Y, ux, uy, box, rate, rng);
    crossed = crossed || std::any_of(s.unwrapY.begin(), s.unwrapY.end(), [](double v) { return v != 0.0; });
    dyn.sample(s, box, t);
    multi.sample(s, box, t);
    historyX.push_back(dx);
    historyY.push_back(dy);
    double sx = 0.0, sy = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      sx += dx[i] * dx[i];
      sy += dy[i] * dy[i];
    }
    expectX.push_back(sx / static_cast<double>(n));
    expectY.push_back(sy / static_cast<double>(n));
  }
  ASSERT_TRUE(crossed);
  const auto r = dyn.result();
  for (std::size_t k = 0; k < r.lag.size(); ++k) {
    EXPECT_NEAR(r.msdX[k], expectX[k], 1e-9 * (1.0 + expectX[k]));
    EXPECT_NEAR(r.msdY[k], expectY[k], 1e-9 * (1.0 + expectY[k]));
  }
  ASSERT_TRUE(std::isfinite(r.diffusionY.sem));
  EXPECT_GT(r.diffusionY.sem, 0.0);
  EXPECT_LT(r.diffusionY.sem, 0.2 * diffusion);
  EXPECT_NEAR(r.diffusionY.mean, diffusion, 4.0 * r.diffusionY.sem);
  EXPECT_NEAR(r.diffusionX.mean, diffusion, 4.0 * r.diffusionX.sem);
  EXPECT_EQ(r.fitPoints, 101u);

  // Origins every 10 samples: the MSD is the mean over origins of the increments since each.
  const auto m = multi.result();
  ASSERT_EQ(m.lag.size(), 201u);
  for (std::size_t k = 0; k < m.lag.size(); k += 7) {
    double sum = 0.0, origins = 0.0;
    for (std::size_t o0 = 0; o0 + k <= 200; o0 += 10) {
      double s = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double ddy = historyY[o0 + k][i] - historyY[o0][i];
        s += ddy * ddy;
      }
      sum += s / static_cast<double>(n);
      origins += 1.0;
    }
    EXPECT_DOUBLE_EQ(m.origins[k], origins);
    EXPECT_NEAR(m.msdY[k], sum / origins, 1e-9 * (1.0 + sum / origins));
  }
  EXPECT_NEAR(m.diffusionY.mean, diffusion, 4.0 * m.diffusionY.sem);
  EXPECT_LT(m.diffusionY.sem, 0.2 * diffusion);
}

TEST(NonAffineDynamics, RejectsTimeGoingBackAndChangedParticleSets) {
  NonAffineDynamics dyn;
  LeesEdwardsBox box(10.0);
  ParticleState s;
  s.resize(3);
  for (int j = 0; j < 3; ++j) s.id[static_cast<std::size_t>(j)] = j;
  dyn.sample(s, box, 1.0);
  EXPECT_THROW(dyn.sample(s, box, 1.0), std::invalid_argument);
  ParticleState t = s;
  t.id[2] = 7;
  EXPECT_THROW(dyn.sample(t, box, 2.0), std::invalid_argument);
}

// The same ballistic motion, written as LAMMPS writes a sheared run: tilt xy = rate t L flipped
// back into [-L/2, L/2] (image flags ix adjusted), streaming vx = rate (y - ylo), image flags
// ix iy, ylo != 0. Read by the dump reader, with the streaming zero at ylo.
TEST(NonAffineDynamics, BallisticMotionFromALammpsStyleDumpWithFlipsAndImageFlags) {
  const std::size_t n = 100;
  const double length = 16.0, rate = 0.02, dt = 2.0, lo = -3.0;
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-0.5, 0.5), pos(0.0, length);
  std::vector<double> x0(n), y0(n), ux(n), uy(n);
  double ux2 = 0.0, uy2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    x0[i] = pos(rng);
    y0[i] = pos(rng);
    ux[i] = u(rng);
    uy[i] = u(rng);
    ux2 += ux[i] * ux[i] / static_cast<double>(n);
    uy2 += uy[i] * uy[i] / static_cast<double>(n);
  }
  const std::string path = (std::filesystem::temp_directory_path() / "rheoband_obs_lammps_ballistic.dump").string();
  int flips = 0;
  {
    std::ofstream out(path);
    for (int step = 0; step <= 30; ++step) {
      const double t = step * dt;
      double xy = rate * t * length;
      const double m = std::floor(xy / length + 0.5);  // LAMMPS flips the tilt past +-L/2
      xy -= m * length;
      flips = static_cast<int>(m);
      out << "ITEM: TIMESTEP\n" << step << "\nITEM: NUMBER OF ATOMS\n" << n
          << "\nITEM: BOX BOUNDS xy xz yz pp pp pp\n"
          << fmt::format("{:.17g} {:.17g} {:.17g}\n", lo + std::min(0.0, xy), lo + length + std::max(0.0, xy), xy)
          << fmt::format("{:.17g} {:.17g} 0\n-0.5 0.5 0\n", lo, lo + length)
          << "ITEM: ATOMS id type x y vx vy ix iy radius\n";
      for (std::size_t i = 0; i < n; ++i) {
        // unwrapped, relative to the cell corner; LAMMPS streams with rate * (y - ylo)
        const double Y = y0[i] + uy[i] * t;
        const double X = x0[i] + ux[i] * t + rate * (y0[i] * t + 0.5 * uy[i] * t * t);
        const double iy = std::floor(Y / length);
        const double y = Y - iy * length;
        const double ix = std::floor((X - iy * xy - xy * y / length) / length);
        const double x = X - iy * xy - ix * length;  // unwrapped x = x + ix Lx + iy xy
        out << fmt::format("{} 1 {:.17g} {:.17g} {:.17g} {:.17g} {} {} 0.5\n", i + 1, x + lo, y + lo,
                           ux[i] + rate * y, uy[i], ix, iy);
      }
    }
  }
  const auto frames = readLammpsDump(path);
  std::filesystem::remove(path);
  ASSERT_EQ(frames.size(), 31u);
  ASSERT_GE(flips, 1);  // the run crossed at least one flip of the tilt
  NonAffineOptions o;
  o.rate = rate;
  o.streamingZeroY = 0.0;
  NonAffineDynamics dyn(o);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    EXPECT_TRUE(frames[f].unwrapped);
    dyn.sample(frames[f].state, frames[f].box, static_cast<double>(f) * dt);
  }
  const auto r = dyn.result();
  for (std::size_t k = 0; k < r.lag.size(); ++k) {
    const double t2 = r.lag[k] * r.lag[k];
    EXPECT_NEAR(r.msdX[k], ux2 * t2, 1e-8 * (1.0 + ux2 * t2));
    EXPECT_NEAR(r.msdY[k], uy2 * t2, 1e-8 * (1.0 + uy2 * t2));
  }
  EXPECT_NEAR(r.meanSquareVx.mean, ux2, 1e-10);
}

}  // namespace
}  // namespace rheoband::particle
