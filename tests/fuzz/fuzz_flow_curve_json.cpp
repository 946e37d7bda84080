// The flow-curve JSON readers: a flow curve's summary.json as `rheoband fit` reads it, and the
// fitted curve (flow_curve.json) as the continuum reads it. Each gives a result or a one-line
// refusal.
#include <cstddef>
#include <cstdint>

#include "coupling/continuum_scene.hpp"
#include "coupling/fit.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = rheoband::fuzz::writeInput(data, size, ".json");
  rheoband::fuzz::expectResultOrRefusal([&] { (void)rheoband::coupling::readFlowCurve(path); });
  rheoband::fuzz::expectResultOrRefusal([&] { (void)rheoband::coupling::loadFlowCurveFile(path); });
  return 0;
}
