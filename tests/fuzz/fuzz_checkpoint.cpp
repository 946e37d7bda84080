// The checkpoint reader: a verified checkpoint or a one-line refusal naming the file. The header's
// checksum rejects nearly every mutation, so the target also feeds the content checks: each input
// is read once as it is and once repaired (the header's payload size, scene hash and checksum set
// to those of the payload, as particle/checkpoint.cpp lays them out).
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "particle/checkpoint.hpp"
#include "tests/fuzz/fuzz_input.hpp"

namespace {
constexpr std::size_t kHeader = 40;  // magic 8, version 4, pad 4, size 8, scene hash 8, checksum 8

std::uint64_t fnv1a64(const std::uint8_t* data, std::size_t size,
                      std::uint64_t h = 14695981039346656037ULL) {
  for (std::size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 1099511628211ULL;
  return h;
}

void repairHeader(std::vector<std::uint8_t>& file) {
  const std::uint64_t payload = file.size() - kHeader;
  std::memcpy(file.data() + 16, &payload, 8);
  std::uint64_t sceneLength = 0;
  if (payload >= 8) std::memcpy(&sceneLength, file.data() + kHeader, 8);
  if (payload >= 8 && sceneLength <= payload - 8) {
    const std::uint64_t hash = fnv1a64(file.data() + kHeader + 8, sceneLength);
    std::memcpy(file.data() + 24, &hash, 8);
  }
  const std::uint64_t sum = fnv1a64(file.data() + kHeader, payload, fnv1a64(file.data(), 32));
  std::memcpy(file.data() + 32, &sum, 8);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = rheoband::fuzz::writeInput(data, size, ".ckpt");
  rheoband::fuzz::expectResultOrRefusal([&] { (void)rheoband::particle::readCheckpoint(path); });
  if (size >= kHeader) {
    std::vector<std::uint8_t> repaired(data, data + size);
    repairHeader(repaired);
    rheoband::fuzz::writeInput(repaired.data(), repaired.size(), ".ckpt");
    rheoband::fuzz::expectResultOrRefusal([&] { (void)rheoband::particle::readCheckpoint(path); });
  }
  return 0;
}
