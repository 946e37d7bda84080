// The Verlet list holds every pair within the list radius, compared with all pairs, on sheared
// boxes at many strains (both sides of the tilt flip).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "particle/initial_state.hpp"
#include "particle/neighbor_list.hpp"

using namespace rheoband::particle;

TEST(NeighborList, HoldsAllPairsAtManyStrainsAndWhileTheOffsetMovesByTheSlack) {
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
    ASSERT_GT(list.offsetSlack(), 1.0);
    std::set<std::pair<int, int>> fromList;
    for (std::size_t i = 0; i < s.size(); ++i) {
      // the pairs of i: partners of higher index, sorted
      for (std::size_t pair = list.pairStart(i); pair < list.pairStart(i + 1); ++pair) {
        ASSERT_EQ(list.pairFirst()[pair], static_cast<int>(i));
        const int j = list.pairSecond()[pair];
        ASSERT_GT(j, static_cast<int>(i));
        if (pair > list.pairStart(i)) {
          ASSERT_GT(j, list.pairSecond()[pair - 1]);
        }
        fromList.insert({s.id[i], s.id[j]});
        fromList.insert({s.id[j], s.id[i]});
      }
    }
    // every pair within the list radius is listed, and every listed pair is within it after an
    // x shift of at most the slack
    std::size_t within = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      for (std::size_t j = 0; j < s.size(); ++j) {
        if (i == j) continue;
        const auto mi = box.minimumImage(s.x[i] - s.x[j], s.y[i] - s.y[j]);
        const double rl = 0.5 * (s.diameter[i] + s.diameter[j]) * (1 + 2 * u) + skin;
        const bool listed = fromList.count({s.id[i], s.id[j]}) > 0;
        if (mi.dx * mi.dx + mi.dy * mi.dy < rl * rl) {
          ++within;
          EXPECT_TRUE(listed) << "strain " << strain << " pair " << s.id[i] << " " << s.id[j];
        } else if (listed) {
          const double dx = std::max(0.0, std::abs(mi.dx) - list.offsetSlack());
          EXPECT_LT(dx * dx + mi.dy * mi.dy, rl * rl) << "strain " << strain;
          // only pairs of the edge rows (a row is less than two list radii high)
          const double edge = 2 * (1.4 * (1 + 2 * u) + skin), length = box.length();
          EXPECT_TRUE(std::min(s.y[i], length - s.y[i]) < edge && std::min(s.y[j], length - s.y[j]) < edge);
        }
      }
    }
    EXPECT_GT(within, s.size());
    // the offset moves by up to the slack, the particles stay: the list still holds every pair
    // within the cutoff (the list radius less the skin) of the new minimum image
    for (double moved : {-0.99, -0.5, 0.5, 0.99}) {
      LeesEdwardsBox later(boxLength(p));
      later.setStrain(strain + moved * list.offsetSlack() / later.length());
      ASSERT_FALSE(list.needsRebuild(s, later));
      for (std::size_t i = 0; i < s.size(); ++i) {
        for (std::size_t j = 0; j < s.size(); ++j) {
          if (i == j) continue;
          const auto mi = later.minimumImage(s.x[i] - s.x[j], s.y[i] - s.y[j]);
          const double rc = 0.5 * (s.diameter[i] + s.diameter[j]) * (1 + 2 * u);
          if (mi.dx * mi.dx + mi.dy * mi.dy < rc * rc) {
            EXPECT_TRUE(fromList.count({s.id[i], s.id[j]}) > 0)
                << "strain " << strain << " offset moved " << moved << " slack";
          }
        }
      }
    }
  }
}

TEST(NeighborList, RebuildRuleCoversTheMovingOffsetAndTheDisplacements) {
  SystemParams p;
  p.n = 500;
  p.phi = 0.8;
  ParticleState s = randomState(p);
  LeesEdwardsBox box(boxLength(p));
  NeighborList list(1.0, 0.3);
  list.build(s, box, false);
  EXPECT_FALSE(list.needsRebuild(s, box));
  const double slack = list.offsetSlack();
  box.setStrain(0.99 * slack / box.length());
  EXPECT_FALSE(list.needsRebuild(s, box));
  box.setStrain(1.01 * slack / box.length());
  EXPECT_TRUE(list.needsRebuild(s, box));
  box.setStrain(0.0);
  s.y[7] += 0.149;  // 2 x displacement just below the skin
  EXPECT_FALSE(list.needsRebuild(s, box));
  s.y[7] += 0.002;
  EXPECT_TRUE(list.needsRebuild(s, box));
}
