// The Verlet list holds every pair within the list radius, compared with all pairs, on sheared
// boxes at many strains (both sides of the tilt flip).
#include <gtest/gtest.h>

#include <set>

#include "particle/initial_state.hpp"
#include "particle/neighbor_list.hpp"

using namespace rheoband::particle;

TEST(NeighborList, MatchesAllPairsAtManyStrains) {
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
    std::set<std::pair<int, int>> fromList, brute;
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (int k = 0; k < list.count(i); ++k) fromList.insert({s.id[i], s.id[list.neighbors(i)[k]]});
      for (std::size_t j = 0; j < s.size(); ++j) {
        if (i == j) continue;
        const auto mi = box.minimumImage(s.x[i] - s.x[j], s.y[i] - s.y[j]);
        const double rl = 0.5 * (s.diameter[i] + s.diameter[j]) * (1 + 2 * u) + skin;
        if (mi.dx * mi.dx + mi.dy * mi.dy < rl * rl) brute.insert({s.id[i], s.id[j]});
      }
    }
    EXPECT_EQ(fromList, brute) << "strain " << strain;
    EXPECT_GT(brute.size(), s.size());
  }
}

TEST(NeighborList, RebuildRuleCoversTheMovingOffset) {
  SystemParams p;
  p.n = 500;
  p.phi = 0.8;
  ParticleState s = randomState(p);
  LeesEdwardsBox box(boxLength(p));
  NeighborList list(1.0, 0.3);
  list.build(s, box, false);
  EXPECT_FALSE(list.needsRebuild(s, box));
  box.setStrain(0.29 / box.length());  // offset moved by 0.29 < skin
  EXPECT_FALSE(list.needsRebuild(s, box));
  box.setStrain(0.31 / box.length());
  EXPECT_TRUE(list.needsRebuild(s, box));
}
