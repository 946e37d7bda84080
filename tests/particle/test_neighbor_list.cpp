// The Verlet list holds every pair within the list radius, compared with all pairs, on sheared
// boxes at many strains (both sides of the tilt flip); and while its rebuild rule says it may
// be kept, every pair inside the cutoff, as the particles move with the flow and off it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include <omp.h>

#include "particle/initial_state.hpp"
#include "particle/neighbor_list.hpp"
#include "particle/simulation.hpp"
#include "particle/threads.hpp"

using namespace rheoband::particle;

namespace {

// Moves every particle with the imposed flow by `strain` (the box too) and then by a random
// displacement of length below `offFlow`, in the sheared plane (U = x + unwrapX, Y = y +
// unwrapY), and maps the result back into the cell as the integrator would.
void moveWithTheFlow(ParticleState& s, LeesEdwardsBox& box, double strain, double offFlow,
                     unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double length = box.length();
  box.setStrain(box.strain() + strain);
  for (std::size_t i = 0; i < s.size(); ++i) {
    const double uPlane = s.x[i] + s.unwrapX[i], yPlane = s.y[i] + s.unwrapY[i];
    double ex = unit(rng), ey = unit(rng);
    const double norm = std::max(1.0, std::sqrt(ex * ex + ey * ey));  // inside the unit disk
    const double uNew = uPlane + strain * (yPlane - 0.5 * length) + offFlow * ex / norm;
    const double yNew = yPlane + offFlow * ey / norm;
    const double image = std::floor(yNew / length);
    s.y[i] = yNew - image * length;
    s.unwrapY[i] = image * length;
    double x = uNew - image * box.offset();
    x -= std::floor(x / length) * length;
    s.x[i] = x;
    s.unwrapX[i] = uNew - x;
  }
}

std::set<std::pair<int, int>> listedPairs(const NeighborList& list, const ParticleState& s) {
  std::set<std::pair<int, int>> pairs;
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t p = list.pairStart(i); p < list.pairStart(i + 1); ++p) {
      const int j = list.pairSecond()[p];
      pairs.insert({s.id[i], s.id[j]});
      pairs.insert({s.id[j], s.id[i]});
    }
  }
  return pairs;
}

}  // namespace

TEST(NeighborList, HoldsAllPairsAtManyStrainsAndWhileTheRuleKeepsIt) {
  SystemParams p;
  p.n = 1500;
  p.phi = 0.8;
  p.seed = 11;
  const double u = 0.05, skin = 0.3;
  for (double strain : {0.0, 0.1, 0.37, 0.5, 0.63, 0.99, 2.41, -0.45}) {
    ParticleState s = randomState(p);
    LeesEdwardsBox box(boxLength(p));
    box.setStrain(strain);
    NeighborList list(1 + 2 * u, skin);
    list.build(s, box, true);  // also exercises the reordering
    for (std::size_t i = 0; i < s.size(); ++i) {
      // the pairs of i: partners of higher index, sorted
      for (std::size_t pair = list.pairStart(i); pair < list.pairStart(i + 1); ++pair) {
        ASSERT_EQ(list.pairFirst()[pair], static_cast<int>(i));
        const int j = list.pairSecond()[pair];
        ASSERT_GT(j, static_cast<int>(i));
        if (pair > list.pairStart(i)) {
          ASSERT_GT(j, list.pairSecond()[pair - 1]);
        }
      }
    }
    const auto fromList = listedPairs(list, s);
    // exactly the pairs within the list radius are listed
    std::size_t within = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (std::size_t j = 0; j < s.size(); ++j) {
        if (i == j) continue;
        const auto mi = box.minimumImage(s.x[i] - s.x[j], s.y[i] - s.y[j]);
        const double rl = 0.5 * (s.diameter[i] + s.diameter[j]) * (1 + 2 * u) + skin;
        const bool inside = mi.dx * mi.dx + mi.dy * mi.dy < rl * rl;
        within += inside ? 1 : 0;
        EXPECT_EQ(fromList.count({s.id[i], s.id[j]}) > 0, inside)
            << "strain " << strain << " pair " << s.id[i] << " " << s.id[j];
      }
    }
    EXPECT_GT(within, s.size());
    // with the flow by up to 0.15 (the image offset moves by 0.15 L, many cell widths) and off
    // it by up to 0.05: while the rule keeps the list, it holds every pair inside the cutoff
    // of the new minimum image, across the y boundary too
    for (const double moved : {0.05, -0.08, 0.15}) {
      const double offFlow = 0.05;
      ParticleState later = s;
      LeesEdwardsBox laterBox = box;
      moveWithTheFlow(later, laterBox, moved, offFlow, 7);
      const bool keep = 2 * offFlow + std::abs(moved) * list.listRadius() + 1e-6 < skin;
      ASSERT_EQ(list.needsRebuild(later, laterBox), !keep) << "strain " << strain << " moved " << moved;
      if (!keep) continue;
      std::size_t close = 0;
      for (std::size_t i = 0; i < s.size(); ++i) {
        for (std::size_t j = 0; j < s.size(); ++j) {
          if (i == j) continue;
          const auto mi = laterBox.minimumImage(later.x[i] - later.x[j], later.y[i] - later.y[j]);
          const double rc = 0.5 * (later.diameter[i] + later.diameter[j]) * (1 + 2 * u);
          if (mi.dx * mi.dx + mi.dy * mi.dy < rc * rc) {
            ++close;
            EXPECT_TRUE(fromList.count({later.id[i], later.id[j]}) > 0)
                << "strain " << strain << " moved with the flow " << moved;
          }
        }
      }
      EXPECT_GT(close, s.size());
    }
  }
}

// The build's loops run on the thread team (the cells' counting sort among them): on 1, 2 and 13
// threads it gives the same reordered particles and the same list, array for array. Fails if
// the sort is not stable across the threads' ranges (the order of a cell's particles then
// depends on the thread count).
TEST(NeighborList, ABuildOnManyThreadsIsTheOneThreadBuild) {
  SystemParams p;
  p.n = 1500;
  p.phi = 0.8;
  p.seed = 3;
  const ParticleState start = randomState(p);
  LeesEdwardsBox box(boxLength(p));
  box.setStrain(0.37);
  threadGrain() = 1;
  auto build = [&](int threads, ParticleState& s) {
    omp_set_num_threads(threads);
    NeighborList list(1.04, 0.3);
    ParticleState moved = start;
    list.build(moved, box, true);  // with the reorder by cell
    // a second build of the reordered state, after the particles moved off their cells
    LeesEdwardsBox later = box;
    moveWithTheFlow(moved, later, 0.05, 0.2, 11);
    list.build(moved, later, false);
    s = moved;
    return list;
  };
  ParticleState one, two, many;
  const NeighborList a = build(1, one), b = build(2, two), c = build(13, many);
  omp_set_num_threads(2);
  threadGrain() = 8192;
  for (const auto* other : {&two, &many}) {
    ASSERT_EQ(one.id, other->id);
    ASSERT_EQ(one.x, other->x);
  }
  for (const NeighborList* other : {&b, &c}) {
    ASSERT_EQ(a.pairCount(), other->pairCount());
    ASSERT_EQ(a.maxPairsPerParticle(), other->maxPairsPerParticle());
    for (std::size_t i = 0; i <= one.size(); ++i) ASSERT_EQ(a.pairStart(i), other->pairStart(i)) << i;
    for (std::size_t q = 0; q < a.pairCount(); ++q) {
      ASSERT_EQ(a.pairFirst()[q], other->pairFirst()[q]) << q;
      ASSERT_EQ(a.pairSecond()[q], other->pairSecond()[q]) << q;
      ASSERT_EQ(a.pairCode()[q], other->pairCode()[q]) << q;
    }
  }
  EXPECT_GT(a.pairCount(), one.size());
}

// The rule's terms, each at its threshold: the strain of the flow alone (a particle moving with
// it has not moved), a displacement off the flow, and a box sheared under particles that stay.
TEST(NeighborList, RebuildRuleCountsDisplacementsOffTheFlowAndTheStrain) {
  SystemParams p;
  p.n = 500;
  p.phi = 0.8;
  const ParticleState start = randomState(p);
  const LeesEdwardsBox box0(boxLength(p));
  ParticleState s = start;
  NeighborList list(1.0, 0.3);
  list.build(s, LeesEdwardsBox(box0), false);
  EXPECT_FALSE(list.needsRebuild(s, box0));
  const double threshold = (0.3 - 1e-6) / list.listRadius();  // |strain| r_list + margin = skin
  for (const double factor : {0.99, 1.01}) {
    ParticleState moved = start;
    LeesEdwardsBox box = box0;
    moveWithTheFlow(moved, box, -factor * threshold, 0.0, 1);
    EXPECT_EQ(list.needsRebuild(moved, box), factor > 1) << factor;
  }
  s.y[7] += 0.149;  // 2 x displacement just below the skin
  EXPECT_FALSE(list.needsRebuild(s, box0));
  s.y[7] += 0.002;
  EXPECT_TRUE(list.needsRebuild(s, box0));
  // particles that stay while the box is sheared by 0.03 have moved against the flow by up to
  // 0.03 L / 2 (more than the skin here; the strain term alone is 0.03 r_list, a tenth of it)
  LeesEdwardsBox sheared = box0;
  sheared.setStrain(0.03);
  ASSERT_GT(0.03 * 0.5 * box0.length(), 0.3);
  EXPECT_TRUE(list.needsRebuild(start, sheared));
}

namespace rheoband::particle {
namespace {

// The integrator decides most steps from a bound on max|D| grown from the peculiar velocities
// (Simulation::listNeedsRebuild), and measures D only when the bound would rebuild. The bound
// must never be below the measured max|D|: in steady shear at a high rate (the affine strain
// term matters) and across the y boundary, step by step through several list builds.
TEST(NeighborList, TheIntegratorsDisplacementBoundHoldsTheMeasuredDisplacement) {
  SystemParams p;
  p.n = 600;
  p.phi = 0.8;
  p.u = 0.02;
  p.damping = 0.5;
  p.seed = 5;
  p.relaxSteps = 200;
  IntegratorParams ip;
  ip.dt = 0.02;
  const double rate = 0.05;
  Simulation sim(p, ip, rate, relaxedState(p, ip));
  sim.setAffineVelocities();
  sim.computeForces(false);
  const long long buildsBefore = sim.neighborList().builds();
  int compared = 0;
  for (int k = 0; k < 1500; ++k) {
    sim.step(false);
    const ParticleState& s = sim.state();
    const double measured2 = sim.neighborList().maxDisplacement2(
        s, sim.box(), [&](std::size_t i) { return s.x[i]; }, [&](std::size_t i) { return s.y[i]; });
    if (!std::isfinite(sim.displacementBound())) continue;  // unknown: the next step measures
    ASSERT_GE(sim.displacementBound() * (1.0 + 1e-12), std::sqrt(measured2)) << "step " << k;
    ++compared;
  }
  EXPECT_GT(compared, 1400);
  EXPECT_GE(sim.neighborList().builds() - buildsBefore, 5) << "the run must cross list builds";
}

}  // namespace
}  // namespace rheoband::particle
