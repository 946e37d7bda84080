#pragma once
// Direct solver for periodic band matrices: A[i][(i + d) mod n] for |d| <= p, all other
// entries zero (the preconditioner of the spectral transient, continuum/spectral.cpp).
//
// A = B + U V^T, B the non-periodic band part (LU with partial pivoting, LAPACK dgbtf2 / dgbtrs
// layout: upper bandwidth 2p after the interchanges) and U V^T the two p x p corner blocks
// (rank 2p, Sherman-Morrison-Woodbury: Z = B^-1 U and the 2p x 2p capacitance matrix
// I + V^T Z factored densely with partial pivoting). Factor: O(n p^2); solve: O(n p).
// Compiled with the project's flags (the SUNDIALS band solver of Debian 12 is unoptimized).
#include <vector>

namespace rheoband::continuum {

class PeriodicBandSolver {
 public:
  PeriodicBandSolver(int n, int halfWidth);  // n >= 4 halfWidth + 1

  int size() const { return n_; }
  int halfWidth() const { return p_; }
  // Entry A[i][(i + d) mod n], d in [-p, p]; set every entry before factor().
  double& at(int i, int d) { return rows_[static_cast<std::size_t>(i) * (2 * p_ + 1) + d + p_]; }
  double at(int i, int d) const {
    return rows_[static_cast<std::size_t>(i) * (2 * p_ + 1) + d + p_];
  }
  // false if a pivot is exactly zero (singular to working precision).
  bool factor();
  // x = A^-1 b (x may be b).
  void solve(const double* b, double* x) const;

 private:
  void bandSolve(double* b) const;
  int n_, p_, kv_, ldab_;
  std::vector<double> rows_;  // A by rows (2p + 1 per row)
  std::vector<double> ab_;    // LU of B, column-major band: B(i, j) at ab_[j ldab + kv + i - j]
  std::vector<int> ipiv_;
  std::vector<double> invDiag_;  // 1 / U(j, j)
  std::vector<double> z_;     // n x 2p, column-major: B^-1 U
  std::vector<double> cap_;   // 2p x 2p capacitance LU (row-major)
  std::vector<int> capPiv_;
  mutable std::vector<double> work_;
};

}  // namespace rheoband::continuum
