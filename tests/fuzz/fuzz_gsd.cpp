// The GSD (HOOMD schema) reader (rheoband analyze): frames or a one-line refusal.
#include <cstddef>
#include <cstdint>

#include "particle/observables/gsd_reader.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = rheoband::fuzz::writeInput(data, size, ".gsd");
  rheoband::fuzz::expectResultOrRefusal([&] { (void)rheoband::particle::readGsd(path); });
  return 0;
}
