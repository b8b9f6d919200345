// `granflow scene`: validates a scene (with --set overrides) and prints the
// effective scene, every key, as TOML to stdout (docs/scene.md). Exit 0 if the
// scene is valid, 78 with the problems on stderr if not.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace granflow {

/// Options of `granflow scene`.
struct SceneOptions {
  std::string scene;              ///< scene file (TOML)
  std::vector<std::string> sets;  ///< --set section.key=value overrides, in order
};

/// Adds the `scene` subcommand to `app`, filling `options` when parsed.
CLI::App* add_scene_command(CLI::App& app, SceneOptions& options);

/// Runs it: returns 0; an invalid scene is a ConfigError.
int scene_command(const SceneOptions& options);

}  // namespace granflow
