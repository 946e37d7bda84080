// The surface JSON reader (surface.json of `rheoband surface`), up to the continuum's interpolant:
// a surface or a one-line refusal.
#include <cstddef>
#include <cstdint>

#include "coupling/continuum_scene.hpp"
#include "coupling/surface_data.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = rheoband::fuzz::writeInput(data, size, ".json");
  rheoband::fuzz::expectResultOrRefusal([&] { (void)rheoband::coupling::loadSurfaceFile(path); });
  return 0;
}
