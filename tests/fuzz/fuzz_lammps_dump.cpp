// The LAMMPS text dump reader (rheoband analyze): frames or a one-line refusal.
#include <cstddef>
#include <cstdint>

#include "particle/observables/lammps_dump_reader.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = rheoband::fuzz::writeInput(data, size, ".dump");
  rheoband::fuzz::expectResultOrRefusal([&] { (void)rheoband::particle::readLammpsDump(path); });
  return 0;
}
