#include "continuum/number_text.hpp"
#include "continuum/surface.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include <Eigen/Dense>

namespace rheoband::continuum {

namespace {


void checkAxis(const std::vector<double>& x, const std::string& where, const std::string& name,
               double lowest) {
  if (x.size() < 2) {
    throw std::invalid_argument(where + ": " + name + " has " + std::to_string(x.size()) +
                                " values; at least 2 are needed");
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || x[i] < lowest) {
      throw std::invalid_argument(where + ": " + name + "[" + std::to_string(i) + "] = " +
                                  numberText(x[i]) + " is outside the allowed range [" + numberText(lowest) +
                                  ", inf)");
    }
    if (i > 0 && !(x[i] > x[i - 1])) {
      throw std::invalid_argument(where + ": " + name + " must be strictly increasing (" + name +
                                  "[" + std::to_string(i) + "] = " + numberText(x[i]) + " after " +
                                  numberText(x[i - 1]) + ")");
    }
  }
}

void checkTable(const std::vector<std::vector<double>>& t, std::size_t m, std::size_t n,
                const std::string& where, const std::string& name, bool sem, bool optional) {
  if (optional && t.empty()) return;
  if (t.size() != m) {
    throw std::invalid_argument(where + ": " + name + " has " + std::to_string(t.size()) +
                                " rows; it must have one per phi (" + std::to_string(m) + ")");
  }
  for (std::size_t i = 0; i < m; ++i) {
    if (t[i].size() != n) {
      throw std::invalid_argument(where + ": " + name + "[" + std::to_string(i) + "] has " +
                                  std::to_string(t[i].size()) +
                                  " values; it must have one per rate (" + std::to_string(n) +
                                  ")");
    }
    for (std::size_t j = 0; j < n; ++j) {
      const double v = t[i][j];
      if (!std::isfinite(v) || (sem && v < 0.0)) {
        throw std::invalid_argument(where + ": " + name + "[" + std::to_string(i) + "][" +
                                    std::to_string(j) + "] = " + numberText(v) + " is not " +
                                    (sem ? "a finite value >= 0" : "finite"));
      }
    }
  }
}

}  // namespace

void validateSurfaceGrid(const SurfaceGrid& g, const std::string& where) {
  checkAxis(g.phi, where, "phi", -std::numeric_limits<double>::infinity());
  checkAxis(g.rate, where, "rate", 0.0);
  const std::size_t m = g.phi.size(), n = g.rate.size();
  checkTable(g.stressXy, m, n, where, "stress_xy", false, false);
  checkTable(g.pressure, m, n, where, "pressure", false, false);
  checkTable(g.stressXySem, m, n, where, "stress_xy_sem", true, true);
  checkTable(g.pressureSem, m, n, where, "pressure_sem", true, true);
}

CardinalSpline::CardinalSpline(std::vector<double> knots) : x_(std::move(knots)) {
  const int n = size();
  k_.assign(static_cast<std::size_t>(n) * n, 0.0);
  if (n < 3) return;  // a line: no curvature
  // A M = B y for the second derivatives M at the knots.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n), b = Eigen::MatrixXd::Zero(n, n);
  std::vector<double> h(n - 1);
  for (int i = 0; i + 1 < n; ++i) h[i] = x_[i + 1] - x_[i];
  for (int i = 1; i + 1 < n; ++i) {
    a(i, i - 1) = h[i - 1];
    a(i, i) = 2.0 * (h[i - 1] + h[i]);
    a(i, i + 1) = h[i];
    b(i, i + 1) = 6.0 / h[i];
    b(i, i) = -6.0 / h[i] - 6.0 / h[i - 1];
    b(i, i - 1) = 6.0 / h[i - 1];
  }
  if (n == 3) {
    // The parabola through three points: one second derivative.
    a(0, 0) = 1.0;
    a(0, 1) = -1.0;
    a(2, 2) = 1.0;
    a(2, 1) = -1.0;
  } else {
    // Not-a-knot: the third derivative is continuous at the second and the last-but-one knot.
    a(0, 0) = -1.0 / h[0];
    a(0, 1) = 1.0 / h[0] + 1.0 / h[1];
    a(0, 2) = -1.0 / h[1];
    a(n - 1, n - 3) = -1.0 / h[n - 3];
    a(n - 1, n - 2) = 1.0 / h[n - 3] + 1.0 / h[n - 2];
    a(n - 1, n - 1) = -1.0 / h[n - 2];
  }
  const Eigen::MatrixXd k = a.fullPivLu().solve(b);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) k_[static_cast<std::size_t>(i) * n + j] = k(i, j);
  }
}

void CardinalSpline::weights(double x, double* value, double* slope) const {
  const int n = size();
  const double xc = std::clamp(x, x_.front(), x_.back());
  int k = static_cast<int>(std::upper_bound(x_.begin(), x_.end(), xc) - x_.begin()) - 1;
  k = std::clamp(k, 0, n - 2);
  const double h = x_[k + 1] - x_[k];
  const double a = (x_[k + 1] - xc) / h, b = 1.0 - a;
  const double c = (a * a * a - a) * h * h / 6.0, d = (b * b * b - b) * h * h / 6.0;
  const double da = -1.0 / h, db = 1.0 / h;
  const double dc = -(3.0 * a * a - 1.0) * h / 6.0, dd = (3.0 * b * b - 1.0) * h / 6.0;
  const double* kk = &k_[static_cast<std::size_t>(k) * n];
  const double* k1 = &k_[static_cast<std::size_t>(k + 1) * n];
  for (int i = 0; i < n; ++i) {
    value[i] = c * kk[i] + d * k1[i];
    slope[i] = dc * kk[i] + dd * k1[i];
  }
  value[k] += a;
  value[k + 1] += b;
  slope[k] += da;
  slope[k + 1] += db;
  if (x != xc) {
    // Linear continuation with the end value and slope.
    for (int i = 0; i < n; ++i) value[i] += slope[i] * (x - xc);
  }
}

FlowSurface::FlowSurface(SurfaceGrid grid) : grid_(std::move(grid)) {
  validateSurfaceGrid(grid_);
  phiSpline_ = CardinalSpline(grid_.phi);
  rateSpline_ = CardinalSpline(grid_.rate);
  const std::size_t m = grid_.phi.size(), n = grid_.rate.size();
  stress_.resize(m * n);
  pressure_.resize(m * n);
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      stress_[i * n + j] = grid_.stressXy[i][j];
      pressure_[i * n + j] = grid_.pressure[i][j];
    }
  }
  eps_ = grid_.rate.front() > 0.0 ? 1e-2 * grid_.rate.front() : 0.0;
}

void FlowSurface::evaluate(double rate, double phi, SurfaceValue& s, SurfaceValue& p) const {
  const int m = phiSpline_.size(), n = rateSpline_.size();
  // The solvers call this millions of times: weights on the stack for the usual grid sizes.
  constexpr int kStack = 128;
  std::array<double, 2 * (kStack + kStack)> stack;
  std::vector<double> heap;
  double* a = stack.data();
  if (m > kStack || n > kStack) {
    heap.resize(2 * static_cast<std::size_t>(m + n));
    a = heap.data();
  }
  double* da = a + m;
  double* b = da + m;
  double* db = b + n;
  phiSpline_.weights(phi, a, da);
  rateSpline_.weights(rate, b, db);
  s = SurfaceValue{};
  p = SurfaceValue{};
  for (int i = 0; i < m; ++i) {
    const double* zs = &stress_[static_cast<std::size_t>(i) * n];
    const double* zp = &pressure_[static_cast<std::size_t>(i) * n];
    double sb = 0.0, sdb = 0.0, pb = 0.0, pdb = 0.0;
    for (int j = 0; j < n; ++j) {
      sb += zs[j] * b[j];
      sdb += zs[j] * db[j];
      pb += zp[j] * b[j];
      pdb += zp[j] * db[j];
    }
    s.value += a[i] * sb;
    s.dRate += a[i] * sdb;
    s.dPhi += da[i] * sb;
    p.value += a[i] * pb;
    p.dRate += a[i] * pdb;
    p.dPhi += da[i] * pb;
  }
  if (eps_ > 0.0) {
    // sigma -> (1 - e) sigma, e = exp(-|g| / eps): the stress vanishes at rest.
    const double e = std::exp(-std::abs(rate) / eps_);
    const double de = rate >= 0.0 ? -e / eps_ : e / eps_;
    s.dRate = s.dRate * (1.0 - e) - s.value * de;
    s.dPhi *= 1.0 - e;
    s.value *= 1.0 - e;
  }
}

SurfaceValue FlowSurface::stress(double rate, double phi) const {
  SurfaceValue s, p;
  evaluate(rate, phi, s, p);
  return s;
}

SurfaceValue FlowSurface::pressure(double rate, double phi) const {
  SurfaceValue s, p;
  evaluate(rate, phi, s, p);
  return p;
}

SurfaceGrid resampleSurface(const SurfaceGrid& grid, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  SurfaceGrid out = grid;
  for (std::size_t i = 0; i < grid.phi.size(); ++i) {
    for (std::size_t j = 0; j < grid.rate.size(); ++j) {
      // Draw both every time so that a missing SEM table does not shift the other's stream.
      const double zs = normal(engine), zp = normal(engine);
      if (!grid.stressXySem.empty()) out.stressXy[i][j] += grid.stressXySem[i][j] * zs;
      if (!grid.pressureSem.empty()) out.pressure[i][j] += grid.pressureSem[i][j] * zp;
    }
  }
  return out;
}

}  // namespace rheoband::continuum
