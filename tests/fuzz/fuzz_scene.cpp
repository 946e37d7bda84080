// The TOML scene with --set overrides. The input is a scene text; lines after a line "#--set" are
// overrides (key=value), applied in order. The scene must be read (unknown keys, the particle and
// continuum keys with their ranges) or refused with one line.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

#include "coupling/continuum_scene.hpp"
#include "coupling/particle_scene.hpp"
#include "coupling/scene.hpp"
#include "tests/fuzz/fuzz_input.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  constexpr std::string_view kSeparator = "\n#--set\n";
  const std::size_t cut = input.find(kSeparator);
  const std::string_view text = input.substr(0, cut);
  const std::string_view overrides =
      cut == std::string_view::npos ? std::string_view() : input.substr(cut + kSeparator.size());
  rheoband::fuzz::expectResultOrRefusal([&] {
    auto scene = rheoband::coupling::Scene::fromString(text, "fuzz scene");
    std::istringstream lines{std::string(overrides)};
    for (std::string line; std::getline(lines, line);) scene.set(line);
    scene.rejectUnknownKeys();
    (void)scene.toToml();
    (void)rheoband::coupling::readParticleScene(scene, true);
    // a flow curve read from a file would let the input name any file of the machine
    if (!scene.has("continuum.flow_curve.file")) (void)rheoband::coupling::readContinuumScene(scene);
  });
  return 0;
}
