#pragma once
// A test of one SIMD path (TEST_P with this fixture, instantiated on every path): skipped, with a
// message, where the CPU lacks the path; the engine runs the path while the test does.
#include <gtest/gtest.h>

#include <string>

#include "particle/simd_path.hpp"

namespace rheoband::particle {

class OnSimdPathTest : public testing::TestWithParam<SimdPath> {
 protected:
  void SetUp() override {
    if (!cpuRunsSimdPath(GetParam())) {
      GTEST_SKIP() << "this CPU lacks the " << simdPathName(GetParam()) << " path";
    }
    setEngineSimdPath(GetParam());
  }
  void TearDown() override { setEngineSimdPath(availableSimdPaths().back()); }
};

inline std::string simdPathTestName(const testing::TestParamInfo<SimdPath>& param) {
  return simdPathName(param.param);
}

#define RHEOBAND_ON_EVERY_SIMD_PATH(suite)                                                   \
  INSTANTIATE_TEST_SUITE_P(EveryPath, suite,                                                 \
                           testing::Values(rheoband::particle::SimdPath::kScalar,            \
                                           rheoband::particle::SimdPath::kAvx2,              \
                                           rheoband::particle::SimdPath::kAvx512),           \
                           rheoband::particle::simdPathTestName)

}  // namespace rheoband::particle
