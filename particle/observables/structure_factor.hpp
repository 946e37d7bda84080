#pragma once
// Static structure factor S(q) = <rho(q) rho(-q)> / N and the partials of the binary mixture,
// radially averaged over the reciprocal lattice of the current sheared (triclinic) cell.
//
// Normalisation: S^{ab}(q) = (2/N) Re <rho_a(q) rho_b(q)*>, a, b in {0 small, 1 large}, for every
// pair (S01 included), so that S = (S00 + S11)/2 + S01 holds exactly for any composition. For the
// paper's equal mixture (N_a = N/2) S^{aa} is the usual per-species (1/N_a) normalisation.
//
// The cell has edge vectors a1 = (L, 0) and a2 = (delta, L), delta = box.wrappedOffset(); its
// reciprocal lattice is q = (2 pi / L) (h, k - h delta / L) for integers h, k. Only half the
// plane is evaluated (h > 0, or h = 0 and any k), since S(q) = S(-q); bins weight each vector of
// the full plane equally.
#include <complex>
#include <cstddef>
#include <memory>
#include <vector>

#include "particle/box.hpp"
#include "particle/state.hpp"

namespace rheoband::particle {

enum class StructureFactorMethod { kFft, kDirect };

struct StructureFactorOptions {
  double qMax = 10.0;          // largest |q| evaluated
  double binWidth = 0.0;       // radial bin width w (bin b: |q| in [(b - 1/2) w, (b + 1/2) w));
                               // 0: 2 pi / L of the first sample
  StructureFactorMethod method = StructureFactorMethod::kFft;
  int assignmentOrder = 4;     // B-spline window: 2 cloud-in-cell, 3 TSC, 4 PCS
  bool interlace = true;       // second grid shifted by half a cell cancels the odd aliases
  double oversampling = 1.5;   // grid points per direction = oversampling * 2 * (largest index)
  double peakQMin = 0.3;       // window searched for the low-q peak S*, q*
  double peakQMax = 3.0;
};

// Fourier components of the partial densities on the half plane of reciprocal vectors with
// 0 < |q| <= qMax: rho_a(q) = sum_{j in a} exp(-i q.r_j) (the sign does not enter S).
struct DensityModes {
  std::vector<int> h, k;
  std::vector<double> qx, qy;
  std::vector<std::complex<double>> rho0, rho1;
  std::size_t n0 = 0, n1 = 0;  // particles per species
};

// Exact sum over particles (phases by recurrence, so each costs one complex multiply).
DensityModes densityModesDirect(const ParticleState& state, const LeesEdwardsBox& box,
                                double qMax);

struct StructureFactorResult {
  std::vector<double> q;            // mean |q| of the vectors in each non-empty bin
  std::vector<double> S, S00, S11, S01;
  // Standard error of S per bin from the spread of the per-sample bin values (samples taken as
  // independent; NaN with one sample). Correlated samples make it too small: sample sparsely.
  std::vector<double> SSem;
  std::vector<double> vectors;      // number of reciprocal vectors (full plane) summed per bin
  double peakQ = 0.0;               // q* and S* = S(q*): the largest S in [peakQMin, peakQMax]
  double peakS = 0.0;
  double peakSSem = 0.0;
  std::size_t samples = 0;
  double binWidth = 0.0;            // q* is known to this resolution
  int gridX = 0, gridY = 0;         // FFT grid used (0 for the direct sum)
};

class StructureFactor {
 public:
  explicit StructureFactor(StructureFactorOptions options = {});
  ~StructureFactor();
  StructureFactor(const StructureFactor&) = delete;
  StructureFactor& operator=(const StructureFactor&) = delete;

  // Adds one configuration to the average; `time` is recorded for nothing but symmetry with the
  // other observables.
  void sample(const ParticleState& state, const LeesEdwardsBox& box, double time = 0.0);
  StructureFactorResult result() const;

  // The modes of one configuration by the configured method (the FFT path deconvolves the
  // assignment window and interlaces).
  DensityModes modes(const ParticleState& state, const LeesEdwardsBox& box);

  const StructureFactorOptions& options() const { return options_; }

 private:
  struct FftWorkspace;
  StructureFactorOptions options_;
  double binWidth_ = 0.0;
  double length_ = 0.0;
  std::vector<double> sumQ_, sumS_, sum00_, sum11_, sum01_, count_;
  std::vector<double> sampleSum_, sampleSum2_;  // per-sample bin means of S, and their squares
  std::vector<double> sampleS_, sampleCount_;    // scratch for the current sample
  std::size_t samples_ = 0;
  std::unique_ptr<FftWorkspace> fft_;
};

}  // namespace rheoband::particle
