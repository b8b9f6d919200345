// --set overrides of scene keys: "section.key=value", where value is read as a
// TOML value (`grid.h=1.25`, `orifice.open=true`, `scene.name="silo 2"`,
// `material.phi_profile=[[0, 0.6], [20, 0.58]]`); a value that is not valid TOML
// is taken as a string (`scene.name=silo2`). Overrides are applied to the parsed
// file table before validation, so they are checked exactly as file values are.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <toml++/toml.h>

namespace granflow {

/// Applies each override to `root` (creating the section table if missing).
/// Records, per full key name ("grid.h"), the override that set it (the last one
/// wins) in `origins`, for messages. A malformed override or an unknown key is
/// appended to `errors` (one message each) and changes nothing.
void apply_overrides(toml::table& root, const std::vector<std::string>& overrides,
                     std::map<std::string, std::string>& origins, std::vector<std::string>& errors);

}  // namespace granflow
