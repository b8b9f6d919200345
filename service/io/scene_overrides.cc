#include "io/scene_overrides.hh"

#include <fmt/format.h>

#include "io/scene_keys.hh"

namespace granflow {

namespace {

/// The TOML value `text` stands for: parsed as `v = text` when that is one valid
/// TOML key/value pair, else the string `text` itself.
toml::table parse_value(const std::string& text) {
  try {
    toml::table t = toml::parse("v = " + text, std::string_view{"--set"});
    if (t.size() == 1 && t.contains("v")) return t;
  } catch (const toml::parse_error&) {
  }
  toml::table t;
  t.insert("v", text);
  return t;
}

}  // namespace

void apply_overrides(toml::table& root, const std::vector<std::string>& overrides,
                     std::map<std::string, std::string>& origins, std::vector<std::string>& errors) {
  for (const std::string& item : overrides) {
    const std::string label = "--set " + item;
    const size_t eq = item.find('=');
    const std::string key = item.substr(0, eq);
    const size_t dot = key.find('.');
    if (eq == std::string::npos || dot == std::string::npos || dot == 0 || dot + 1 == key.size()) {
      errors.push_back(fmt::format("{}: expected section.key=value, e.g. --set grid.h=1.25", label));
      continue;
    }
    const std::string section = key.substr(0, dot), name = key.substr(dot + 1);
    if (!find_scene_key(section, name)) {
      errors.push_back(fmt::format("{}: unknown key {} (see docs/scene.md)", label, key));
      continue;
    }
    toml::node* sec = root.get(section);
    if (!sec) sec = &root.insert(section, toml::table{}).first->second;
    toml::table* table = sec->as_table();
    if (!table) {
      errors.push_back(fmt::format("{}: [{}] in the scene file is not a table", label, section));
      continue;
    }
    const toml::table parsed = parse_value(item.substr(eq + 1));
    parsed.get("v")->visit([&](const auto& v) { table->insert_or_assign(name, v); });
    origins[key] = label;
  }
}

}  // namespace granflow
