#include "cli/scene_command.hh"

#include <cstdio>

#include "io/scene_file.hh"

namespace granflow {

CLI::App* add_scene_command(CLI::App& app, SceneOptions& o) {
  CLI::App* cmd = app.add_subcommand("scene", "Validate a scene and print the effective scene (every key) as TOML.");
  cmd->add_option("scene", o.scene, "Scene file (TOML, see docs/scene.md)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--set", o.sets, "Override a scene key, e.g. --set grid.h=1.25 (repeatable)")
      ->type_name("SECTION.KEY=VALUE")
      ->allow_extra_args(false);
  cmd->footer("Example:\n  granflow scene config/silo_seed.toml --set orifice.width=6.5 > effective.toml");
  return cmd;
}

int scene_command(const SceneOptions& o) {
  const std::string text = scene_to_toml(load_scene(o.scene, o.sets));
  std::fputs(text.c_str(), stdout);
  return 0;
}

}  // namespace granflow
