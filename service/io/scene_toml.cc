// scene_to_toml(): the effective scene as TOML text, every key of scene_keys()
// in order, each with a comment giving its unit and meaning.
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "io/quoted_string.hh"
#include "io/scene_file.hh"
#include "io/scene_keys.hh"

namespace granflow {

namespace {

/// A double as a TOML float that reads back to the same bits (shortest round trip).
std::string toml_real(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = fmt::format("{}", v);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}


std::string value_text(const SceneKey& k, Scene& s) {
  switch (k.kind) {
    case KeyKind::Real: return toml_real(*k.real(s));
    case KeyKind::Integer: return fmt::format("{}", *k.integer(s));
    case KeyKind::Boolean: return *k.boolean(s) ? "true" : "false";
    case KeyKind::String: return quoted_string(*k.text(s));
    case KeyKind::Profile: {
      std::string out = "[";
      for (const auto& [z, phi] : *k.profile(s))
        out += fmt::format("{}[{}, {}]", out.size() > 1 ? ", " : "", toml_real(z), toml_real(phi));
      return out + "]";
    }
  }
  return "";
}

}  // namespace

std::string scene_to_toml(const Scene& scene) {
  Scene s = scene;  // the accessors take a mutable Scene; this copy is only read
  std::string out = fmt::format(
      "# Effective granflow scene '{}' (every key; DEM units: d, tau = sqrt(d/g), m g/d^2).\n", s.name);
  std::string_view section;
  for (const SceneKey& k : scene_keys()) {
    if (k.section != section) {
      section = k.section;
      out += fmt::format("\n[{}]\n", section);
    }
    const std::string line = fmt::format("{} = {}", k.name, value_text(k, s));
    const std::string unit = k.unit.empty() ? "" : fmt::format("{}: ", k.unit);
    out += fmt::format("{:<30} # {}{}\n", line, unit, k.help);
  }
  return out;
}

}  // namespace granflow
