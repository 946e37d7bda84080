// rheoband import lammps DIR --out OUT: a finished LAMMPS run of an export, read back into the
// summary of `shear` and the points of `band` (coupling/lammps_import.hpp).
#include <cstdio>
#include <memory>
#include <string>

#include "coupling/cli/common.hpp"
#include "coupling/lammps_import.hpp"

namespace rheoband::cli {

namespace {
struct ImportCommand {
  std::string dir;
  std::string out = "out";
};
}  // namespace

void registerImport(CLI::App& app) {
  auto* sub = app.add_subcommand("import", "read another engine's run back into rheoband's results");
  sub->require_subcommand(1);
  auto cmd = std::make_shared<ImportCommand>();
  auto* lammps = sub->add_subcommand("lammps", "summary.json (keys of `shear`, points of `band`) of an exported LAMMPS run");
  lammps->add_option("dir", cmd->dir, "folder of `rheoband export lammps` after `lmp -in in.lammps` ran there")
      ->required();
  lammps->add_option("--out", cmd->out, "output directory")->capture_default_str();
  lammps->callback([cmd]() {
    coupling::writeLammpsImport(cmd->dir, cmd->out);
    std::printf("import lammps: %s/summary.json\n", cmd->out.c_str());
  });
}

}  // namespace rheoband::cli
