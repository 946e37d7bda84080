#include "continuum/periodic_band.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace rheoband::continuum {

PeriodicBandSolver::PeriodicBandSolver(int n, int halfWidth)
    : n_(n), p_(halfWidth), kv_(2 * halfWidth), ldab_(3 * halfWidth + 1) {
  if (p_ < 1 || n_ < 3 * p_ + 1) {
    throw std::invalid_argument("PeriodicBandSolver needs n >= 3 p + 1, got n = " +
                                std::to_string(n) + ", p = " + std::to_string(halfWidth));
  }
  const auto un = static_cast<std::size_t>(n_);
  const auto up = static_cast<std::size_t>(p_);
  rows_.assign(un * (2 * up + 1), 0.0);
  ab_.assign(un * static_cast<std::size_t>(ldab_), 0.0);
  ipiv_.assign(un, 0);
  invDiag_.assign(un, 0.0);
  z_.assign(un * 2 * up, 0.0);
  cap_.assign(4 * up * up, 0.0);
  capPiv_.assign(2 * up, 0);
  work_.assign(un + 6 * up, 0.0);
}

bool PeriodicBandSolver::factor() {
  const int n = n_, p = p_, kv = kv_, ld = ldab_;
  const int kl = p, ku = p;
  std::fill(ab_.begin(), ab_.end(), 0.0);
  std::fill(z_.begin(), z_.end(), 0.0);
  // B (inside the band, no wrap) into the band storage; the corners into U (n x 2p):
  // column c < p of U goes with e_{n-p+c} of V (top-right block), c >= p with e_{c-p}.
  for (int i = 0; i < n; ++i) {
    for (int d = -p; d <= p; ++d) {
      const int j = i + d;
      const double v = at(i, d);
      if (j < 0) {
        z_[static_cast<std::size_t>(j + n - (n - p)) * n + i] = v;
      } else if (j >= n) {
        z_[static_cast<std::size_t>(p + j - n) * n + i] = v;
      } else {
        ab_[static_cast<std::size_t>(j) * ld + kv + i - j] = v;
      }
    }
  }
  // Band LU with partial pivoting (dgbtf2).
  int ju = 0;
  for (int j = 0; j < n; ++j) {
    double* col = &ab_[static_cast<std::size_t>(j) * ld];
    const int km = std::min(kl, n - 1 - j);
    int jp = 0;
    double best = std::abs(col[kv]);
    for (int i = 1; i <= km; ++i) {
      if (std::abs(col[kv + i]) > best) {
        best = std::abs(col[kv + i]);
        jp = i;
      }
    }
    ipiv_[j] = j + jp;
    if (best == 0.0 || !std::isfinite(best)) return false;
    ju = std::max(ju, std::min(j + ku + jp, n - 1));
    if (jp != 0) {
      for (int c = j; c <= ju; ++c) {
        double* cc = &ab_[static_cast<std::size_t>(c) * ld];
        std::swap(cc[kv + j - c], cc[kv + j + jp - c]);
      }
    }
    if (km > 0) {
      const double inv = 1.0 / col[kv];
      for (int i = 1; i <= km; ++i) col[kv + i] *= inv;
      for (int c = j + 1; c <= ju; ++c) {
        double* cc = &ab_[static_cast<std::size_t>(c) * ld];
        const double t = cc[kv + j - c];
        if (t != 0.0) {
          for (int i = 1; i <= km; ++i) cc[kv + j + i - c] -= col[kv + i] * t;
        }
      }
    }
  }
  for (int j = 0; j < n; ++j) invDiag_[j] = 1.0 / ab_[static_cast<std::size_t>(j) * ld + kv];
  // Z = B^-1 U, capacitance S = I + V^T Z (V^T picks rows n-p..n-1, then 0..p-1).
  const int m = 2 * p;
  for (int c = 0; c < m; ++c) bandSolve(&z_[static_cast<std::size_t>(c) * n]);
  auto vrow = [&](int r) { return r < p ? n - p + r : r - p; };
  for (int r = 0; r < m; ++r) {
    for (int c = 0; c < m; ++c) {
      cap_[static_cast<std::size_t>(r) * m + c] =
          (r == c ? 1.0 : 0.0) + z_[static_cast<std::size_t>(c) * n + vrow(r)];
    }
  }
  for (int k = 0; k < m; ++k) {
    int piv = k;
    for (int r = k + 1; r < m; ++r) {
      if (std::abs(cap_[static_cast<std::size_t>(r) * m + k]) >
          std::abs(cap_[static_cast<std::size_t>(piv) * m + k])) {
        piv = r;
      }
    }
    capPiv_[k] = piv;
    if (piv != k) {
      for (int c = 0; c < m; ++c) {
        std::swap(cap_[static_cast<std::size_t>(k) * m + c], cap_[static_cast<std::size_t>(piv) * m + c]);
      }
    }
    const double d = cap_[static_cast<std::size_t>(k) * m + k];
    if (d == 0.0 || !std::isfinite(d)) return false;
    for (int r = k + 1; r < m; ++r) {
      const double f = cap_[static_cast<std::size_t>(r) * m + k] / d;
      cap_[static_cast<std::size_t>(r) * m + k] = f;
      for (int c = k + 1; c < m; ++c) {
        cap_[static_cast<std::size_t>(r) * m + c] -= f * cap_[static_cast<std::size_t>(k) * m + c];
      }
    }
  }
  return true;
}

namespace {

// b <- B^-1 b for a fixed half-width P: the unknowns still being updated are kept in a window of
// locals (registers), so the sequential chain per row is one multiply-add instead of a store and
// a reload. pad points at b - 3P of a buffer with 3P zeros on each side (the windows read up to
// 2P + 1 rows past each end); entries of the band storage outside the matrix are zero (never
// written by factor()).
template <int P>
void bandSolveFixed(const double* ab, const int* ipiv, const double* invDiag, int n, double* pad) {
  constexpr int kl = P, kv = 2 * P, ld = 3 * P + 1;
  double* b = pad + 3 * P;
  static_assert(P == 4, "the register window below is written out for P = 4");
  // Forward: row interchanges and L (unit lower, kl multipliers per column). The window
  // w0..w4 = b[j..j+4] is named (not an array) so that the interchange, a switch, keeps it in
  // registers.
  double w0 = b[0], w1 = b[1], w2 = b[2], w3 = b[3], w4 = b[4];
  for (int j = 0; j < n; ++j) {
    switch (ipiv[j] - j) {
      case 1: std::swap(w0, w1); break;
      case 2: std::swap(w0, w2); break;
      case 3: std::swap(w0, w3); break;
      case 4: std::swap(w0, w4); break;
      default: break;
    }
    const double* col = ab + static_cast<std::size_t>(j) * ld + kv;
    const double bj = w0;
    b[j] = bj;
    w0 = w1 - col[1] * bj;
    w1 = w2 - col[2] * bj;
    w2 = w3 - col[3] * bj;
    w3 = w4 - col[4] * bj;
    w4 = b[j + kl + 1];
  }
  // Backward: U with upper bandwidth kv.
  double u[kv + 1];
  for (int i = 0; i <= kv; ++i) u[i] = b[n - 1 - i];
  for (int j = n - 1; j >= 0; --j) {
    const double* col = ab + static_cast<std::size_t>(j) * ld + kv;
    const double t = u[0] * invDiag[j];
    b[j] = t;
    for (int i = 1; i <= kv; ++i) u[i] -= col[-i] * t;
    for (int i = 0; i < kv; ++i) u[i] = u[i + 1];
    u[kv] = b[j - kv - 1];
  }
}

}  // namespace

// b <- B^-1 b with the band LU (dgbtrs, no transpose).
void PeriodicBandSolver::bandSolve(double* b) const {
  const int n = n_, kl = p_, kv = kv_, ld = ldab_;
  if (p_ == 4) {
    double* pad = work_.data();
    std::fill(pad, pad + 3 * p_, 0.0);
    std::copy(b, b + n, pad + 3 * p_);
    std::fill(pad + 3 * p_ + n, pad + 6 * p_ + n, 0.0);
    bandSolveFixed<4>(ab_.data(), ipiv_.data(), invDiag_.data(), n, pad);
    std::copy(pad + 3 * p_, pad + 3 * p_ + n, b);
    return;
  }
  for (int j = 0; j + 1 < n; ++j) {
    const int km = std::min(kl, n - 1 - j);
    const int l = ipiv_[j];
    if (l != j) std::swap(b[l], b[j]);
    const double* col = &ab_[static_cast<std::size_t>(j) * ld];
    const double bj = b[j];
    for (int i = 1; i <= km; ++i) b[j + i] -= col[kv + i] * bj;
  }
  for (int j = n - 1; j >= 0; --j) {
    const double* col = &ab_[static_cast<std::size_t>(j) * ld];
    const double t = b[j] * invDiag_[j];  // a multiply: a division would sit on the critical path
    b[j] = t;
    for (int i = std::max(0, j - kv); i < j; ++i) b[i] -= col[kv + i - j] * t;
  }
}

void PeriodicBandSolver::solve(const double* b, double* x) const {
  const int n = n_, p = p_, m = 2 * p;
  if (x != b) std::copy(b, b + n, x);
  bandSolve(x);
  // w = S^-1 V^T y, x = y - Z w.
  double w[64];
  std::vector<double> big;
  double* wp = w;
  if (m > 64) {
    big.resize(static_cast<std::size_t>(m));
    wp = big.data();
  }
  for (int r = 0; r < m; ++r) wp[r] = x[r < p ? n - p + r : r - p];
  // Whole rows were interchanged in factor() (getrf style): all interchanges first, then L.
  for (int k = 0; k < m; ++k) {
    if (capPiv_[k] != k) std::swap(wp[k], wp[capPiv_[k]]);
  }
  for (int k = 0; k < m; ++k) {
    for (int r = k + 1; r < m; ++r) wp[r] -= cap_[static_cast<std::size_t>(r) * m + k] * wp[k];
  }
  for (int k = m - 1; k >= 0; --k) {
    for (int c = k + 1; c < m; ++c) wp[k] -= cap_[static_cast<std::size_t>(k) * m + c] * wp[c];
    wp[k] /= cap_[static_cast<std::size_t>(k) * m + k];
  }
  for (int c = 0; c < m; ++c) {
    const double* zc = &z_[static_cast<std::size_t>(c) * n];
    const double wc = wp[c];
    if (wc == 0.0) continue;
    for (int i = 0; i < n; ++i) x[i] -= zc[i] * wc;
  }
}

}  // namespace rheoband::continuum
