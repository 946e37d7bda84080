#pragma once
// Profiles along the gradient direction y in equal bins of the Lees-Edwards cell: the lab-frame
// streaming velocity v_x(y), the local shear rate dv_x/dy, the number density and area fraction,
// and, when the run passes them, the shear stress, the normal stress -sigma_yy, the contact number
// z(y) and the cavity fraction (particle/observables/cavity_profile.hpp). Samples are
// grouped into windows of strain; each window gives one profile, and the result is the mean over
// windows with the standard error of that mean (windows as independent blocks).
//
// Local rate: central differences of the window-mean v_x at the bin centres, closed periodically
// by the Lees-Edwards velocity jump (v_x one period up is v_x + rate L), so an affine flow gives
// exactly `rate` in every bin.
#include <cstddef>
#include <vector>

#include "particle/box.hpp"
#include "particle/state.hpp"

namespace rheoband::particle {

struct FlowProfileOptions {
  int bins = 50;
  double rate = 0.0;          // imposed rate (the velocity jump across the boundary is rate L)
  double windowStrain = 1.0;  // strain per averaging window
};

// Optional per-particle inputs that only the force loop can provide (indexed like the state).
struct ProfileInputs {
  // Per-particle shear stress contribution W_i (virial plus kinetic part if wanted), normalised so
  // that sum_i W_i = area * sigma_xy; the bin value is sum_{i in bin} W_i / bin area.
  const std::vector<double>* stressXy = nullptr;
  const std::vector<double>* contacts = nullptr;  // contacts per particle; z(y) is their mean
  // Per-particle normal stress contribution N_i, normalised so that sum_i N_i = area * (-sigma_yy):
  // in steady state the y-momentum balance makes its profile flat across bands.
  const std::vector<double>* normalStress = nullptr;
  // Per-bin cavity fraction of this sample (CavityProfile on the same bins). It is costly, so a
  // run may pass it on some samples only: a window's value is the mean over the samples that
  // carry it (NaN in a window without any).
  const std::vector<double>* cavityFraction = nullptr;
};

struct ProfileWindow {
  double timeStart = 0.0, timeEnd = 0.0, strainStart = 0.0, strainEnd = 0.0;
  std::size_t samples = 0;
  std::size_t cavitySamples = 0;
  std::vector<double> vx, localRate, density, areaFraction, stressXy, normalStress, z,
      cavityFraction;  // per bin
};

struct FlowProfilesResult {
  std::vector<double> y;  // bin centres
  // Mean over windows and its standard error, per bin (sem is NaN with fewer than 2 windows).
  std::vector<double> vx, vxSem, localRate, localRateSem, density, densitySem, areaFraction,
      areaFractionSem, stressXy, stressXySem, normalStress, normalStressSem, z, zSem, cavityFraction,
      cavityFractionSem;
  bool hasStress = false, hasNormalStress = false, hasContacts = false, hasCavities = false;
  std::vector<ProfileWindow> windows;
};

class FlowProfiles {
 public:
  explicit FlowProfiles(FlowProfileOptions options = {});
  void setRate(double rate) { options_.rate = rate; }
  void sample(const ParticleState& state, const LeesEdwardsBox& box, double time,
              const ProfileInputs& inputs = {});
  // Ends the current window early (at a rate change, or at the end of a run); a window without
  // samples is dropped.
  void closeWindow();
  FlowProfilesResult result() const;
  const std::vector<ProfileWindow>& windows() const { return windows_; }

 private:
  FlowProfileOptions options_;
  double length_ = 0.0;
  bool open_ = false;
  bool hasStress_ = false, hasNormalStress_ = false, hasContacts_ = false, hasCavities_ = false;
  ProfileWindow current_;
  std::vector<double> count_, sumVx_, sumArea_, sumStress_, sumNormal_, sumContacts_, sumCavity_;
  std::vector<ProfileWindow> windows_;
};

// Periodic central-difference rate of a Lees-Edwards velocity profile (bins of equal width).
std::vector<double> localShearRate(const std::vector<double>& vx, double length, double rate);

}  // namespace rheoband::particle
