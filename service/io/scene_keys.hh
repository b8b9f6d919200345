// SceneKey: the table of every key a scene file may hold ([section] name), with
// its TOML type, unit, one-line meaning, simple range and where it lives in the
// Scene struct (model/scene.hh). The loader (scene_file.cc), the --set overrides
// and scene_to_toml all walk this one table, so a key exists everywhere or
// nowhere. Rules that relate two keys (h <= width, the orifice inside the base,
// ...) are not here but in scene_file.cc.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "model/scene.hh"

namespace granflow {

/// TOML type of a scene key's value.
enum class KeyKind {
  Real,     ///< a number (a TOML float, or an integer which is converted)
  Integer,  ///< a TOML integer that fits an int
  Boolean,  ///< true / false
  String,   ///< a TOML string
  Profile,  ///< an array of [z, phi] pairs of numbers
};

/// Name of a key kind as a user reads it in a message ("a number", ...).
std::string_view kind_name(KeyKind kind);

/// One end of a range: the value and whether the end itself is allowed.
struct Bound {
  double value = 0;
  bool inclusive = true;
};

/// The piecewise-linear phi(z) profile type of MaterialParams.
using PhiProfile = std::vector<std::pair<double, double>>;

/// One scene key. Exactly the accessor matching `kind` is set; it returns the
/// address of the member inside a Scene.
struct SceneKey {
  std::string_view section;  ///< TOML table, e.g. "grid"
  std::string_view name;     ///< key inside the table, e.g. "h"
  KeyKind kind = KeyKind::Real;
  std::string_view unit;     ///< DEM unit of the value ("d", "d/tau", "m g/d^2", "" for none)
  std::string_view help;     ///< one-line meaning
  std::optional<Bound> lo;   ///< lower end of the allowed range (for a Profile: of each phi)
  std::optional<Bound> hi;   ///< upper end of the allowed range (for a Profile: of each phi)

  double* (*real)(Scene&) = nullptr;
  int* (*integer)(Scene&) = nullptr;
  bool* (*boolean)(Scene&) = nullptr;
  std::string* (*text)(Scene&) = nullptr;
  PhiProfile* (*profile)(Scene&) = nullptr;

  /// "section.name", the key's name in messages and in --set.
  std::string full_name() const;
  /// The range as a user reads it: "> 0", "in (0, 0.74]", "" when unbounded.
  std::string range_text() const;
  /// Whether `v` lies in [lo, hi] (respecting open ends). NaN and inf are never in range
  /// of a bounded key; the loader rejects non-finite numbers before this.
  bool in_range(double v) const;
};

/// Every scene key, grouped by section in file order ([scene] first).
const std::vector<SceneKey>& scene_keys();

/// The sections in file order, each once.
const std::vector<std::string_view>& scene_sections();

/// The key section.name, or nullptr if there is no such key.
const SceneKey* find_scene_key(std::string_view section, std::string_view name);

}  // namespace granflow
