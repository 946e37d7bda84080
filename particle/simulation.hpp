#pragma once
// One simulated system: state, Lees-Edwards box, neighbour list and the velocity-Verlet
// integrator (the LAMMPS scheme: half kick, drift, boundary remap, forces with the half-step
// velocities in the damping, half kick). The shear rate is imposed through the box only:
// no thermostat, no SLLOD; velocities are lab-frame and jump by rate * L across y.
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "particle/box.hpp"
#include "particle/drift.hpp"
#include "particle/neighbor_list.hpp"
#include "particle/pair_forces.hpp"
#include "particle/state.hpp"
#include "particle/system_params.hpp"

namespace rheoband::particle {

// Thrown when the integration breaks down (non-finite values or an overlap explosion).
class BlowUp : public std::runtime_error {
 public:
  BlowUp(long long step, long long particleId, const std::string& what);
  long long step;
  long long particleId;
};

// Global means of one sampled step. Stresses resist the flow (sigma_xy > 0 at rate > 0);
// pressure is compressive positive. "kinetic" uses the peculiar velocity v - rate (y - L/2) x.
struct Thermo {
  double stressXYVirial, stressXYKinetic;
  double stressXXVirial, stressYYVirial, stressXXKinetic, stressYYKinetic;
  double pressureVirial, pressureKinetic;
  double energyPerParticle;
  double zRepulsive, zAttractive;  // contacts per particle, 2 pairs / N
  double granularTemperature;      // <|c|^2> / 2 per particle (2D, m = 1)
  double stressXY() const { return stressXYVirial + stressXYKinetic; }
  double pressure() const { return pressureVirial + pressureKinetic; }
  double z() const { return zRepulsive + zAttractive; }
};

class Simulation {
 public:
  Simulation(const SystemParams& system, const IntegratorParams& integrator, double rate,
             ParticleState state, double strain = 0.0, long long step = 0);

  // Advances one step; with `sample`, the force evaluation also fills the pair sums.
  void step(bool sample = false);
  // `steps` unsampled steps, with the same bits as that many step(false) calls but without
  // bringing the state up to date between them (the fast path of long runs).
  void advance(long long steps);
  // Recomputes forces for the current positions (e.g. at the start of a run).
  void computeForces(bool sample);
  Thermo thermo() const;  // from the last sampled force evaluation and the current velocities

  void setRate(double rate) { rate_ = rate; }
  double rate() const { return rate_; }
  double time() const { return static_cast<double>(step_) * integrator_.dt; }
  long long stepCount() const { return step_; }
  const ParticleState& state() const { return state_; }
  ParticleState& mutableState() {  // the next step re-reads the state
    recordsCurrent_ = false;
    // the positions may change in any way: the next list check measures D
    displacementBound_ = std::numeric_limits<double>::infinity();
    return state_;
  }
  const LeesEdwardsBox& box() const { return box_; }
  const PairSums& pairSums() const { return sums_; }
  const NeighborList& neighborList() const { return list_; }
  // The integrator's bound on the rebuild rule's max|D| since the list build (tests).
  double displacementBound() const { return displacementBound_; }
  const SystemParams& system() const { return system_; }
  const IntegratorParams& integrator() const { return integrator_; }
  // Sets all velocities to the affine profile v_x = rate (y - L/2), zero total momentum.
  void setAffineVelocities();
  // The random start overlaps deeply by construction: its relaxation turns the check off.
  void setOverlapCheck(bool on) { overlapCheck_ = on; }

 private:
  // First half kick, drift, remap; returns the largest squared peculiar velocity.
  double driftAndRemap();
  // strain += rate dt on `box`; the drift's parameters in the box then.
  DriftParams advanceStrain(LeesEdwardsBox& box) const;
  // The rebuild rule (neighbor_list.hpp) from displacementBound_, after a drift whose largest
  // squared peculiar velocity was maxPeculiar2; measures max|D| only when the bound is too large.
  bool listNeedsRebuild(double maxPeculiar2);
  // The bound after one more step: B + dt (max|w| + |rate| B).
  double grownBound(double bound, double maxPeculiar2) const;
  double maxDisplacement2() const;  // the largest |D|^2 of the rebuild rule, measured
  void setImageBit(std::size_t i, bool away);
  void rebuildImageBits();
  void computeForces(bool sample, bool rebuild, double halfKick);
  void checkFinite();
  // One step, leaving the state's arrays stale on the fast path (see syncState).
  void stepFast(bool sample);
  // Up to maxSteps unsampled steps in one run of the thread team, a drift and a force pass per
  // step separated by barriers (instead of a team run for each): the bits of as many
  // stepFast(false) calls. Stops early where a step needs the caller: the rebuild bound would
  // rebuild (kCheck: the step's drift is done, its forces are not), or a blow-up.
  enum class TeamStop { kDone, kCheck, kEscape, kOverlap };
  struct TeamSteps {
    long long steps;      // whole steps taken
    TeamStop stop;
    double maxPeculiar2;  // of the last drift
  };
  template <class Potential>
  TeamSteps teamSteps(const Potential& potential, long long maxSteps);
  // The blow-up of a drift that left a particle outside the cell.
  [[noreturn]] void throwEscape();
  // The last drift over all threads: whether a particle escaped, the largest squared peculiar
  // velocity; with applyEvents, the image bits of the particles that crossed or wrapped.
  struct DriftSummary {
    bool escaped;
    double maxPeculiar2;
  };
  DriftSummary summarizeDrift(double invLength, bool applyEvents);
  // Inside advance() the hot loop keeps positions and velocities in the packed records and the
  // forces in the pair buffer, and defers the closing half kick of an unsampled step to the
  // next drift (the same two roundings, (v + h f) + h f, without the store in between). The
  // state's x, y, vx, vy, fx, fy are brought up to date before any public call returns.
  void syncState();
  void packRecords();  // state -> records and force buffer

  SystemParams system_;
  IntegratorParams integrator_;
  double rate_;
  ParticleState state_;  // x, y, vx, vy, fx, fy stale inside advance() (stateCurrent_)
  LeesEdwardsBox box_;
  NeighborList list_;
  PairSums sums_;
  PairBuffer pairBuffer_;
  ThreadRanges driftRanges_;  // the drift's own: a core's speed differs between the two passes
  std::vector<DriftOutput> driftOut_;     // per thread
  std::vector<std::uint64_t> imageBits_;  // bit i: particle i is some images away from the cell
  // a bound on the rebuild rule's max|D| since the build (infinite: unknown, measure it)
  double displacementBound_ = std::numeric_limits<double>::infinity();
  long long step_;
  bool overlapCheck_ = true;
  bool stateCurrent_ = true;      // state_ holds the present x, y, vx, vy, fx, fy
  bool recordsCurrent_ = false;  // the records hold the present x, y (and v, see kickPending_)
  bool kickPending_ = false;     // records' v lack the closing half kick with buffer's force
};

}  // namespace rheoband::particle
