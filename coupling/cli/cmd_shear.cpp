// placeholder: being written
#include "coupling/cli/common.hpp"
namespace rheoband::cli {
void registerShear(CLI::App& app) { app.add_subcommand("shear", "one steady-shear run"); }
}  // namespace rheoband::cli
