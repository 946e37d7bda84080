#pragma once
// Fourier pseudo-spectral momentum form (Dhont) on the periodic domain [0, L):
//   rho dg/dt = d2/dy2 [ s(g) ],   s = sigma_loc(g) - [gradient term],
// the same equation as integrateMomentum (continuum/transient.hpp) but with the unknowns the
// rates g_j at N equispaced points y_j = (j + 1/2) L / N and every y-derivative taken exactly on
// the trigonometric interpolant (FFTW, real-to-complex). The k = 0 mode of the right-hand side
// is set to zero, so mean(g) is conserved to round-off. No dealiasing (the profiles are resolved;
// the error falls geometrically with N).
//
// Time stepping: CVODE BDF on optimized serial vectors (continuum/fast_nvector.hpp), Newton with
// GMRES (SPGMR, linear tolerance 0.01 of the Newton one) on the exact Jacobian-vector product
// (three FFTs), left-preconditioned by I - gamma J_FD, with J_FD the fourth-order
// finite-difference Jacobian of the same operator on the same points (periodic band of
// half-width 4, continuum/periodic_band.hpp). The preconditioner is exact up to the ratio of the
// spectral to the five-point symbol (at most pi^2 / (16/3) ~ 1.85 per second derivative, at the
// Nyquist mode); measured on the benchmark transient: 2.5 to 3 GMRES iterations per Newton
// iteration.
#include <vector>

#include "continuum/steady.hpp"
#include "continuum/transient.hpp"

namespace rheoband::continuum {

// g0: rates at y_j = (j + 1/2) L / N (N >= 16, even or odd); its mean is the imposed rate.
// The result's y, g, snapshots are at the same points; jacobianEvaluations counts the
// preconditioner (FD Jacobian) evaluations, linearIterations the GMRES iterations.
TransientResult integrateMomentumSpectral(const SteadyProblem& problem, std::vector<double> g0,
                                          const TransientOptions& options);

// Cell stresses s_j of a periodic profile with spectral derivatives (for diagnostics and tests).
std::vector<double> spectralStresses(const SteadyProblem& problem, const std::vector<double>& g);

}  // namespace rheoband::continuum
