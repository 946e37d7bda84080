// rheoband export lammps SCENE --out DIR: the scene as a LAMMPS input (coupling/lammps_export.hpp).
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "coupling/cli/common.hpp"
#include "coupling/default_scenes.hpp"
#include "coupling/lammps_export.hpp"

namespace rheoband::cli {

void registerExport(CLI::App& app) {
  auto* sub = app.add_subcommand("export", "write a scene as another engine's input");
  sub->require_subcommand(1);
  auto cmd = std::make_shared<CommonOptions>();
  auto* lammps = sub->add_subcommand(
      "lammps", "in.lammps, its data file and potential table: `lmp -in in.lammps` runs the scene in DIR");
  addCommonOptions(*lammps, *cmd, false);  // no scene: the shear default
  lammps->callback([cmd]() {
    const coupling::Scene scene = loadScene(*cmd, coupling::kShearDefaultScene);
    coupling::writeLammpsExport(scene, cmd->out, cmd->scene.empty() ? std::vector<std::string>{} : std::vector<std::string>{cmd->scene});
    std::printf("export lammps: %s/%s; run `lmp -in %s` there, then `rheoband import lammps %s --out OUT`\n",
                cmd->out.c_str(), coupling::kLammpsInput, coupling::kLammpsInput, cmd->out.c_str());
  });
}

}  // namespace rheoband::cli
