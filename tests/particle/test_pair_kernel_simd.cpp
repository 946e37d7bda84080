// The AVX-512 pair kernel (packed records, pair_kernel_avx512.hpp) against the generic one:
// the same forces, velocities after the half kick and blow-up detection, bit for bit, on sheared
// random configurations across the y boundary, for both potentials. Built with -march=native;
// skipped where the compiler does not target AVX-512.
#include <gtest/gtest.h>

#include <cstring>

#include "particle/initial_state.hpp"
#include "particle/neighbor_list.hpp"
#include "particle/pair_forces.hpp"

using namespace rheoband::particle;

namespace {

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

TEST(PairKernelSimd, PackedKernelGivesTheGenericKernelsBits) {
#if defined(__AVX512F__)
  for (double strain : {0.0, 0.31, 0.5, -0.77}) {
    for (int threads : {1, 3}) {
      expectSameBits(SoftAttraction{0.05}, strain, 0.02, threads);
      expectSameBits(SoftAttraction{2e-4}, strain, 1e-4, threads);
      expectSameBits(HarmonicRepulsion{}, strain, 0.02, threads);
      expectSameBits(SoftAttraction{0.05}, strain, 0.02, threads, true);
    }
  }
#else
  GTEST_SKIP() << "the compiler does not target AVX-512 here: the packed kernel is not built";
#endif
}
