#pragma once
// Scenes a command runs when given none. They are the files examples/shear_default.toml and
// examples/pipeline_default.toml, compiled in at build time (coupling/CMakeLists.txt), so the
// example and the program's default cannot drift apart.
namespace rheoband::coupling {

extern const char* const kShearDefaultScene;
extern const char* const kPipelineDefaultScene;

}  // namespace rheoband::coupling
