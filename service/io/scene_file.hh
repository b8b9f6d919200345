// Scene files: TOML text <-> Scene (model/scene.hh). Every table and key of a
// scene file is listed, with units and defaults, in docs/scene.md and in
// scene_keys.cc; every key is optional and defaults to the Scene struct's value.
//
// Loading validates everything before anything runs: an unknown table or key, a
// value of the wrong type, or one out of range is a ConfigError whose message
// names the key, the file and the line, e.g.
//   config/x.toml:12: grid.h = -1: must be > 0
// All problems of a file are reported together, one per line of the message.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "model/scene.hh"

namespace granflow {

/// Reads the scene file `path`, applies `overrides` ("section.key=value", as given
/// to --set; see scene_overrides.hh) to the parsed table, then validates and
/// converts it. Scene::source is set to `path`. Throws ConfigError.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

/// As load_scene, from TOML text; `source` names it in messages (and Scene::source).
Scene parse_scene(std::string_view toml_text, const std::string& source,
                  const std::vector<std::string>& overrides = {});

/// The effective scene as TOML text with every key (a comment gives each key's
/// unit and meaning); parse_scene() of it gives back the same Scene (but source).
std::string scene_to_toml(const Scene& scene);

}  // namespace granflow
