// Every SIMD path of the engine (simd_kernels.hpp: scalar, AVX2, AVX-512) against the generic
// code: the packed pair kernel's forces, velocities after the half kick and blow-up detection on
// sheared random configurations across the y boundary, for both potentials; the drift against
// its reference loop; the list build's pairs. Bit for bit. Each test runs once per path; a path
// this CPU lacks is reported as skipped.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "particle/drift.hpp"
#include "particle/initial_state.hpp"
#include "particle/neighbor_list.hpp"
#include "particle/pair_forces.hpp"
#include "particle/simd_path.hpp"
#include "tests/particle/simd_path_test.hpp"

using namespace rheoband::particle;

namespace {

using OnSimdPath = OnSimdPathTest;

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

// threeSizes: a third diameter for every seventh particle, so that the packed kernel reads d_ij
// per pair instead of the two-size code table
template <class Potential>
void expectSameBits(const Potential& pot, double strain, double rate, int threads,
                    bool threeSizes = false) {
  SystemParams p;
  p.n = 3001;  // not a multiple of 8: chunks end in partial vectors
  p.phi = 0.82;
  p.seed = 5;
  ParticleState s = randomState(p);
  if (threeSizes) {
    for (std::size_t i = 0; i < s.size(); i += 7) s.diameter[i] = 1.2;
  }
  for (std::size_t i = 0; i < s.size(); ++i) {  // velocities of either sign, of order 0.1
    s.vx[i] = 0.1 * std::sin(1.3 * static_cast<double>(i));
    s.vy[i] = 0.1 * std::cos(0.7 * static_cast<double>(i));
  }
  LeesEdwardsBox box(boxLength(p));
  box.setStrain(strain);
  NeighborList list(pot.cutoff(), 0.3);
  list.build(s, box, true);
  ASSERT_EQ(list.pairCode() == nullptr, threeSizes);
  ParticleState generic = s, packed = s;
  PairBuffer bufferGeneric, bufferPacked;
  omp_set_num_threads(threads);
  threadGrain() = 1;
  const ForceParams fp{0.7, rate};
  const auto a = computePairForces<Potential, false, GenericKernel>(pot, fp, generic, box, list, bufferGeneric,
                                                                    nullptr, 0.01);
  const auto b = computePairForces<Potential, false, PackedKernel>(pot, fp, packed, box, list, bufferPacked,
                                                                   nullptr, 0.01);
  threadGrain() = 8192;
  omp_set_num_threads(2);
  EXPECT_EQ(a.brokenId, b.brokenId);
  EXPECT_EQ(a.nonFinite, b.nonFinite);
  std::size_t nonzero = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    ASSERT_TRUE(sameBits(generic.fx[i], packed.fx[i])) << "particle " << i << " strain " << strain;
    ASSERT_TRUE(sameBits(generic.fy[i], packed.fy[i])) << "particle " << i;
    ASSERT_TRUE(sameBits(generic.vx[i], packed.vx[i])) << "particle " << i;
    ASSERT_TRUE(sameBits(generic.vy[i], packed.vy[i])) << "particle " << i;
    nonzero += generic.fx[i] != 0.0 ? 1 : 0;
  }
  EXPECT_GT(nonzero, s.size() / 2);  // the random start overlaps: most particles feel a force
}

}  // namespace

TEST_P(OnSimdPath, PackedKernelGivesTheGenericKernelsBits) {
  for (double strain : {0.0, 0.31, 0.5, -0.77}) {
    for (int threads : {1, 3}) {
      expectSameBits(SoftAttraction{0.05}, strain, 0.02, threads);
      expectSameBits(SoftAttraction{2e-4}, strain, 1e-4, threads);
      expectSameBits(HarmonicRepulsion{}, strain, 0.02, threads);
      expectSameBits(SoftAttraction{0.05}, strain, 0.02, threads, true);
    }
  }
}

namespace {

// Arrays for a drift of n particles in a box of side 10: positions anywhere in the cell, steps
// of up to a unit (many particles cross the y and x boundaries), unwrapped y several images away
// (a third of them in the cell's own image)
struct DriftCase {
  std::vector<double> records, force, ux, uy;
  explicit DriftCase(std::size_t n, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      for (double v : {10.0 * unit(rng), 10.0 * unit(rng), 4.0 * unit(rng) - 2.0,
                       4.0 * unit(rng) - 2.0})
        records.push_back(v);
      force.push_back(2.0 * unit(rng) - 1.0);
      force.push_back(2.0 * unit(rng) - 1.0);
      const double image = unit(rng) < 0.3 ? 0.0 : std::floor(7.0 * unit(rng)) - 3.0;
      uy.push_back(10.0 * image + 2.0 * unit(rng) - 1.0);  // rounds up or down
      ux.push_back(100.0 * unit(rng));
    }
    records[4 * 5 + 1] = 0.0;   // exactly on the lower edge
    records[4 * 6] = 0.0;  // drifts to -1e-17, and -1e-17 + L rounds to L
    records[4 * 6 + 2] = -2e-17;
    force[2 * 6] = 0.0;
  }
  DriftArrays arrays() { return {records.data(), force.data(), ux.data(), uy.data()}; }
  std::vector<std::uint64_t> imageBits(double invLength) const {
    std::vector<std::uint64_t> bits(uy.size() / 64 + 1, 0);
    for (std::size_t i = 0; i < uy.size(); ++i) {
      if (awayFromCell(uy[i], invLength)) bits[i / 64] |= std::uint64_t{1} << (i % 64);
    }
    return bits;
  }
};

// The fast drift (the path's driftRecords, then driftUnwrapped) against driftReference on
// [begin, end).
template <bool kPendingKick>
void expectSameDrift(DriftCase reference, DriftCase fast, std::size_t begin, std::size_t end,
                     double offset, bool expectEscape, const SimdKernels& kernels) {
  const DriftParams p{0.5, 0.25, 10.0, offset, 0.3, 0.1, 0.15, 0.03};
  // the largest squared peculiar velocity, (vx - rate (y - L/2), vy) at the half step
  double expectedW2 = 0.0;
  for (std::size_t i = begin; i < end; ++i) {
    const double* r = &reference.records[4 * i];
    const double fx = reference.force[2 * i], fy = reference.force[2 * i + 1];
    const double kick = kPendingKick ? 2.0 : 1.0;  // the deferred closing kick, then the opening
    double vx = r[2], vy = r[3];
    for (int k = 0; k < static_cast<int>(kick); ++k) {
      vx += p.half * fx;
      vy += p.half * fy;
    }
    const double wx = vx - p.rate * (r[1] - 5.0);
    expectedW2 = std::max(expectedW2, wx * wx + vy * vy);
  }
  int escaped = 0;
  double maxW2 = 0.0;
  driftReference<kPendingKick>(reference.records.data(), reference.force.data(),
                               reference.ux.data(), reference.uy.data(), p, begin, end, escaped,
                               maxW2);
  const std::vector<std::uint64_t> bits = fast.imageBits(p.invLength);
  DriftOutput out;
  driftRange(kernels, kPendingKick, fast.arrays(), bits.data(), p, begin, end, out);
  ASSERT_EQ(kernels.path, engineSimdPath());
  const std::vector<DriftEvent> events(out.events.begin(),
                                       out.events.begin() + static_cast<long>(out.eventCount));
  EXPECT_EQ(escaped, expectEscape ? 1 : 0);
  EXPECT_EQ(escaped, out.escaped);
  EXPECT_TRUE(sameBits(maxW2, out.maxPeculiar2)) << maxW2 << " " << out.maxPeculiar2;
  if (!expectEscape) {
    EXPECT_GT(events.size(), (end - begin) / 50) << "the case must exercise the crossings and wraps";
    EXPECT_TRUE(std::is_sorted(events.begin(), events.end(),
                               [](const DriftEvent& a, const DriftEvent& b) { return a.index < b.index; }));
    EXPECT_EQ(maxW2, expectedW2);
  }
  auto same = [](const std::vector<double>& a, const std::vector<double>& b, const char* name) {
    for (std::size_t k = 0; k < a.size(); ++k)
      ASSERT_TRUE(sameBits(a[k], b[k]) || (std::isnan(a[k]) && std::isnan(b[k])))
          << name << "[" << k << "]: " << a[k] << " vs " << b[k];
  };
  same(reference.records, fast.records, "records");
  same(reference.ux, fast.ux, "unwrapX");
  same(reference.uy, fast.uy, "unwrapY");
}

}  // namespace

// The fast drifts against the reference loop, which updates every particle's unwrapped
// coordinates: positions, velocities (with the pending kick and the velocity jump across y),
// unwrapped coordinates, the largest peculiar velocity and the blow-up flag, bit for bit;
// ranges that start and end inside a vector (and inside a word of the image bits).
TEST_P(OnSimdPath, DriftGivesTheReferenceBits) {
  const DriftCase plain(1013, 7);
  std::size_t crossings = 0;  // the case must exercise the remap
  for (std::size_t i = 0; i < 1013; ++i) {
    const double y = plain.records[4 * i + 1] + 0.5 * (plain.records[4 * i + 3] +
                                                       0.25 * plain.force[2 * i + 1]);
    crossings += (y < 0.0 || y >= 10.0) ? 1 : 0;
  }
  ASSERT_GT(crossings, 30u);
  const SimdKernels& simd = engineKernels();
  {
    for (double offset : {3.7, -2.1}) {
      expectSameDrift<true>(plain, plain, 3, 1013, offset, false, simd);
      expectSameDrift<false>(plain, plain, 0, 1000, offset, false, simd);
      expectSameDrift<false>(plain, plain, 70, 130, offset, false, simd);
    }
    DriftCase escaping = plain;
    escaping.records[4 * 100 + 2] = 1e3;  // flies out of the cell in one step
    expectSameDrift<true>(escaping, escaping, 0, 1013, 3.7, true, simd);
    DriftCase notFinite = plain;
    notFinite.force[2 * 1003 + 1] = std::numeric_limits<double>::quiet_NaN();  // last vector
    expectSameDrift<false>(notFinite, notFinite, 8, 1008, -2.1, true, simd);
  }
}

// The thread ranges follow the cores' measured speeds, so the sums must not depend on them:
// forces (and the pair sums of a sampled step) with skewed ranges, including a thread of one
// particle and ranges that cut through a chunk, equal those of one thread bit for bit.
TEST_P(OnSimdPath, AnyPartitionOfThreadsGivesTheOneThreadBits) {
  SystemParams p;
  p.n = 3001;
  p.phi = 0.82;
  p.seed = 9;
  ParticleState s = randomState(p);
  for (std::size_t i = 0; i < s.size(); ++i) {
    s.vx[i] = 0.1 * std::sin(1.3 * static_cast<double>(i));
    s.vy[i] = 0.1 * std::cos(0.7 * static_cast<double>(i));
  }
  LeesEdwardsBox box(boxLength(p));
  box.setStrain(0.31);
  const SoftAttraction pot{0.05};
  NeighborList list(pot.cutoff(), 0.3);
  list.build(s, box, true);
  const ForceParams fp{0.7, 0.02};
  threadGrain() = 1;
  auto forces = [&](int threads, std::vector<std::size_t> bounds, bool sample) {
    omp_set_num_threads(threads);
    ParticleState copy = s;
    PairBuffer buffer;
    PairSums sums;
    sums.resize(copy.size());
    buffer.ranges.adaptive = false;
    buffer.ranges.prepare(copy.size(), threads);
    if (!bounds.empty()) buffer.ranges.bounds = bounds;
    if (sample) {
      computePairForces<SoftAttraction, true>(pot, fp, copy, box, list, buffer, &sums, 0.01);
    } else {
      computePairForces<SoftAttraction, false, PackedKernel>(pot, fp, copy, box, list, buffer,
                                                              nullptr, 0.01);
    }
    EXPECT_EQ(buffer.ranges.bounds, bounds.empty() ? buffer.ranges.bounds : bounds);
    return std::make_pair(copy, sums);
  };
  for (const bool sample : {false, true}) {
    const auto [one, oneSums] = forces(1, {}, sample);
    const std::vector<std::vector<std::size_t>> partitions = {
        {0, 2999, 3001}, {0, 1, 3001}, {0, 100, 1500, 1501, 3001}, {0, 777, 2100, 3001}};
    for (const auto& bounds : partitions) {
      const auto [many, manySums] = forces(static_cast<int>(bounds.size()) - 1, bounds, sample);
      for (std::size_t i = 0; i < s.size(); ++i) {
        ASSERT_TRUE(sameBits(one.fx[i], many.fx[i])) << "particle " << i << " bounds " << bounds[1];
        ASSERT_TRUE(sameBits(one.fy[i], many.fy[i])) << "particle " << i;
        ASSERT_TRUE(sameBits(one.vx[i], many.vx[i])) << "particle " << i;
        if (sample) {
          ASSERT_TRUE(sameBits(oneSums.virialXY[i], manySums.virialXY[i])) << "particle " << i;
          ASSERT_TRUE(sameBits(oneSums.energy[i], manySums.energy[i])) << "particle " << i;
        }
      }
    }
  }
  threadGrain() = 8192;
  omp_set_num_threads(2);
}

// The list build's candidate test on the path: the same pairs as the scalar path's, in a sheared
// box across both boundaries.
TEST_P(OnSimdPath, ListBuildGivesTheScalarPathsPairs) {
  SystemParams p;
  p.n = 2003;
  p.phi = 0.8;
  p.seed = 3;
  const ParticleState start = randomState(p);
  LeesEdwardsBox box(boxLength(p));
  box.setStrain(0.43);
  auto pairsOn = [&](SimdPath path) {
    setEngineSimdPath(path);
    ParticleState s = start;
    NeighborList list(1.04, 0.3);
    list.build(s, box, true);
    std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
    for (std::size_t k = 0; k < list.pairCount(); ++k)
      pairs.emplace_back(list.pairFirst()[k], list.pairSecond()[k]);
    return pairs;
  };
  const auto scalar = pairsOn(SimdPath::kScalar);
  const auto here = pairsOn(GetParam());
  EXPECT_GT(scalar.size(), 2 * start.size());
  EXPECT_EQ(scalar, here);
}

RHEOBAND_ON_EVERY_SIMD_PATH(OnSimdPath);
