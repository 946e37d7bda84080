#pragma once
// Non-affine dynamics (paper, "Microscopic dynamics"): the non-affine position
//   r_naff(t) = r(t) - x_hat * integral_0^t rate * (y(t') - L/2) dt'
// from the unwrapped trajectory (x + unwrapX, y + unwrapY), with the affine integral taken by the
// trapezoidal rule between samples (exact for a y that is linear between samples). The L/2 is the
// engine's streaming profile v_x = rate * (y - L/2); other programs put the zero of the
// streaming velocity elsewhere (LAMMPS: at ylo, i.e. y = 0 once the cell is moved to the
// origin), which `streamingZeroY` sets: a wrong zero adds a spurious drift rate * offset * t.
// The MSD is resolved in x and y, from the first sample or averaged over time origins every
// `originEvery` samples (lags counted in samples: sample at a steady interval); the mean-squared
// non-affine velocity uses (vx - rate (y - L/2), vy) at each sample; D_y (and D_x) come from the
// slope of the long-time MSD, MSD = 2 D t, with an uncertainty from the spread of the slopes of
// independent particle groups.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "particle/box.hpp"
#include "particle/state.hpp"

namespace rheoband::particle {

struct NonAffineOptions {
  double rate = 0.0;       // imposed shear rate (setRate changes it during ramps)
  double fitFrom = 0.5;    // D from the MSD points with lag >= fitFrom * (largest lag)
  int groups = 10;         // particle groups (by id) for the slope uncertainty
  double streamingZeroY = std::numeric_limits<double>::quiet_NaN();  // NaN: L/2 (the engine)
  int originEvery = 0;     // a new time origin every this many samples; 0: the first sample only
  int maxOrigins = 50;     // no new origins after this many (memory: 2 doubles per particle each)
};

struct MeanWithError {
  double mean = 0.0;
  double sem = 0.0;
};

struct NonAffineResult {
  std::vector<double> lag;          // lag time (mean over the origins that reached this lag)
  std::vector<double> msdX, msdY;   // <dx_naff^2>, <dy_naff^2>
  std::vector<double> origins;      // number of time origins averaged at each lag
  MeanWithError meanSquareVx, meanSquareVy;  // <(vx - rate (y - y0))^2>, <vy^2>, y0 = L/2 or streamingZeroY
  MeanWithError diffusionX, diffusionY;      // slope / 2 of the long-time MSD
  std::size_t fitPoints = 0;
  std::size_t samples = 0;
};

class NonAffineDynamics {
 public:
  explicit NonAffineDynamics(NonAffineOptions options = {});
  void setRate(double rate) { options_.rate = rate; }  // applies from the next sample interval
  void sample(const ParticleState& state, const LeesEdwardsBox& box, double time);
  NonAffineResult result() const;

 private:
  struct Origin {
    std::size_t index;
    double time;
    std::vector<double> xn, yn;  // non-affine positions by particle id at the origin
  };
  NonAffineOptions options_;
  std::vector<double> yPrev_, affine_, xn_, yn_;  // by particle id
  std::vector<std::uint8_t> seen_;
  double tPrev_ = 0.0;
  std::size_t particles_ = 0;
  std::size_t samples_ = 0;
  std::vector<Origin> origins_;
  // Sums over origins, per lag (in samples).
  std::vector<double> lagSum_, lagCount_, msdXSum_, msdYSum_;
  std::vector<std::vector<double>> groupXSum_, groupYSum_;  // per lag, per group
  std::vector<double> v2x_, v2y_;
  std::vector<double> groupCount_;
};

// Mean of a time series and its standard error from `blocks` consecutive block means (blocking
// keeps correlated samples from faking a small error).
MeanWithError blockMeanSem(const std::vector<double>& series, int blocks = 10);

}  // namespace rheoband::particle
