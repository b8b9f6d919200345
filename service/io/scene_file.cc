#include "io/scene_file.hh"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include "io/scene_keys.hh"
#include "io/scene_overrides.hh"
#include "model/errors.hh"

namespace granflow {

namespace {

/// One load: the parsed table, where each value came from, and the problems found.
class SceneReader {
 public:
  SceneReader(toml::table& root, std::string source, std::map<std::string, std::string> origins)
      : root_(root), source_(std::move(source)), origins_(std::move(origins)) {}

  /// Checks tables and keys, reads every key present into `scene`, then the rules
  /// that relate keys. Returns the problems (empty: `scene` is valid).
  std::vector<std::string> read(Scene& scene) {
    check_structure();
    for (const SceneKey& k : scene_keys())
      if (const toml::node* n = node(k)) read_key(k, *n, scene);
    if (errors_.empty()) check_relations(scene);
    // Report in file order (overrides and defaults, which have no line, first).
    std::stable_sort(errors_.begin(), errors_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::string> out;
    for (auto& e : errors_) out.push_back(std::move(e.second));
    return out;
  }

 private:
  toml::table& root_;
  std::string source_;
  std::map<std::string, std::string> origins_;  // full key -> "--set ..." that set it
  std::vector<std::pair<long, std::string>> errors_;  // (line, 0 if none; message)

  const toml::node* node(const SceneKey& k) const {
    const toml::table* sec = root_[k.section].as_table();
    return sec ? sec->get(k.name) : nullptr;
  }

  /// "file:line" of a value from the file, the --set that set it, or the file alone
  /// (for a default).
  /// The line a problem is sorted by: the file line of a value from the file, else 0.
  long line_of(const std::string& key, const toml::node* n) const {
    return n && !origins_.count(key) ? static_cast<long>(n->source().begin.line) : 0;
  }

  void add(const std::string& key, const toml::node* n, std::string message) {
    errors_.emplace_back(line_of(key, n), std::move(message));
  }

  std::string where(const std::string& key, const toml::node* n) const {
    if (auto it = origins_.find(key); it != origins_.end()) return it->second;
    if (n && n->source().begin.line > 0) return fmt::format("{}:{}", source_, n->source().begin.line);
    return source_;
  }

  static std::string value_text(const toml::node& n) {
    if (n.is_table()) return "{...}";
    std::ostringstream os;
    n.visit([&](const auto& v) { os << v; });
    std::string s = os.str();
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s;
  }

  static std::string type_text(const toml::node& n) {
    std::ostringstream os;
    os << n.type();
    return os.str();
  }

  void fail(const SceneKey& k, const toml::node* n, const std::string& reason) {
    const std::string key = k.full_name();
    add(key, n, fmt::format("{}: {} = {}: {}", where(key, n), key, n ? value_text(*n) : "?", reason));
  }

  /// A problem with a value that may be the default (no node): the message shows the
  /// effective value.
  void fail_value(const SceneKey& k, double value, const std::string& reason) {
    const std::string key = k.full_name();
    const toml::node* n = node(k);
    add(key, n, fmt::format("{}: {} = {}{}: {}", where(key, n), key, n ? value_text(*n) : fmt::format("{}", value),
                                  n ? "" : " (default)", reason));
  }

  /// " (did you mean grid.h?)" when `name` is a key of some section, else "".
  static std::string hint(std::string_view name) {
    for (const SceneKey& k : scene_keys())
      if (k.name == name) return fmt::format(" (did you mean {}?)", k.full_name());
    return "";
  }

  void check_structure() {
    const auto& sections = scene_sections();
    for (auto&& [name, value] : root_) {
      const std::string sec(name.str());
      if (std::find(sections.begin(), sections.end(), sec) == sections.end()) {
        if (value.is_table())
          add("", &value, fmt::format("{}: unknown table [{}] (scene tables: {})", where("", &value), sec,
                                        fmt::join(sections, ", ")));
        else
          add("", &value, fmt::format("{}: unknown key {}: every key belongs to a table{}", where("", &value), sec,
                                        hint(sec)));
        continue;
      }
      const toml::table* table = value.as_table();
      if (!table) {
        add("", &value, fmt::format("{}: {} must be a table [{}], got {}", where("", &value), sec, sec,
                                      type_text(value)));
        continue;
      }
      for (auto&& [key, v] : *table) {
        if (find_scene_key(sec, key.str())) continue;
        std::vector<std::string_view> known;
        for (const SceneKey& k : scene_keys())
          if (k.section == sec) known.push_back(k.name);
        const std::string elsewhere = hint(key.str());
        add("", &v, fmt::format("{}: unknown key {}.{}{}", where("", &v), sec, key.str(),
                                      elsewhere.empty() ? fmt::format(" (keys of [{}]: {})", sec, fmt::join(known, ", "))
                                                        : elsewhere));
      }
    }
  }

  /// A number as a double (a TOML integer or float), or nothing.
  static std::optional<double> number(const toml::node& n) {
    if (n.is_floating_point()) return n.as_floating_point()->get();
    if (n.is_integer()) return static_cast<double>(n.as_integer()->get());
    return std::nullopt;
  }

  bool check_number(const SceneKey& k, const toml::node& n, double v) {
    if (!std::isfinite(v)) {
      fail(k, &n, "must be a finite number");
      return false;
    }
    if (!k.in_range(v)) {
      fail(k, &n, "must be " + k.range_text());
      return false;
    }
    return true;
  }

  void read_key(const SceneKey& k, const toml::node& n, Scene& scene) {
    const std::string expected = fmt::format("expected {}, got {}", kind_name(k.kind), type_text(n));
    switch (k.kind) {
      case KeyKind::Real: {
        const auto v = number(n);
        if (!v) return fail(k, &n, expected);
        if (check_number(k, n, *v)) *k.real(scene) = *v;
        return;
      }
      case KeyKind::Integer: {
        if (!n.is_integer()) return fail(k, &n, expected);
        const int64_t v = n.as_integer()->get();
        if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
          return fail(k, &n, "is too large for an integer key");
        if (check_number(k, n, static_cast<double>(v))) *k.integer(scene) = static_cast<int>(v);
        return;
      }
      case KeyKind::Boolean:
        if (!n.is_boolean()) return fail(k, &n, expected);
        *k.boolean(scene) = n.as_boolean()->get();
        return;
      case KeyKind::String:
        if (!n.is_string()) return fail(k, &n, expected);
        if (n.as_string()->get().empty()) return fail(k, &n, "must not be empty");
        *k.text(scene) = n.as_string()->get();
        return;
      case KeyKind::Profile:
        return read_profile(k, n, scene);
    }
  }

  void read_profile(const SceneKey& k, const toml::node& n, Scene& scene) {
    const toml::array* rows = n.as_array();
    if (!rows) return fail(k, &n, fmt::format("expected {}, got {}", kind_name(k.kind), type_text(n)));
    PhiProfile profile;
    for (size_t i = 0; i < rows->size(); ++i) {
      const toml::array* row = (*rows)[i].as_array();
      const auto z = row && row->size() == 2 ? number((*row)[0]) : std::nullopt;
      const auto phi = row && row->size() == 2 ? number((*row)[1]) : std::nullopt;
      if (!z || !phi) return fail(k, &n, fmt::format("entry {} must be a pair [z, phi] of numbers", i));
      if (!std::isfinite(*z) || *z < 0) return fail(k, &n, fmt::format("entry {}: z must be finite and >= 0", i));
      if (!profile.empty() && *z <= profile.back().first)
        return fail(k, &n, fmt::format("entry {}: z must increase from entry to entry", i));
      if (!std::isfinite(*phi) || !k.in_range(*phi))
        return fail(k, &n, fmt::format("entry {}: phi must be {}", i, k.range_text()));
      profile.emplace_back(*z, *phi);
    }
    *k.profile(scene) = std::move(profile);
  }

  const SceneKey& key(std::string_view section, std::string_view name) const { return *find_scene_key(section, name); }

  /// Of keys that together break a rule, the one to name: the first set by --set
  /// (the likely cause), else the first set in the file, else the first.
  const SceneKey& pick(std::initializer_list<const SceneKey*> keys) const {
    for (const SceneKey* k : keys)
      if (origins_.count(k->full_name())) return *k;
    for (const SceneKey* k : keys)
      if (node(*k)) return *k;
    return **keys.begin();
  }

  /// The rules that relate keys; the keys' own ranges hold already.
  void check_relations(const Scene& s) {
    const auto& c = s.container;
    const double hmax = std::min(c.width, c.height);
    if (s.grid.h > hmax)
      fail_value(key("grid", "h"), s.grid.h,
                 fmt::format("must be <= min(container.width, container.height) = {}", hmax));
    if (s.material.fill_height > c.height)
      fail_value(key("material", "fill_height"), s.material.fill_height,
                 fmt::format("must be <= container.height = {}", c.height));
    const SceneKey& rheology = key("material", "rheology");
    if (s.material.rheology != "local" && s.material.rheology != "nonlocal")
      fail(rheology, node(rheology), "must be \"local\" or \"nonlocal\"");
    if (s.yield.mu_min > s.yield.mu_max)
      fail_value(key("yield", "mu_min"), s.yield.mu_min, fmt::format("must be <= yield.mu_max = {}", s.yield.mu_max));

    const double left = s.orifice.center - s.orifice.width / 2, right = s.orifice.center + s.orifice.width / 2;
    if (left < 0 || right > c.width) {
      const SceneKey& k = pick({&key("orifice", "center"), &key("orifice", "width")});
      fail_value(k, k.name == "center" ? s.orifice.center : s.orifice.width,
                 fmt::format("orifice outside the base: the slot [{}, {}] (orifice.center = {}, orifice.width = {}) "
                             "must lie inside [0, container.width = {}]",
                             left, right, s.orifice.center, s.orifice.width, c.width));
    }

    if (s.push.x_min > s.push.x_max)
      fail_value(key("push", "x_min"), s.push.x_min, fmt::format("must be <= push.x_max = {}", s.push.x_max));
    if (s.push.x_max > c.width)
      fail_value(key("push", "x_max"), s.push.x_max, fmt::format("must be <= container.width = {}", c.width));
    if (s.packing.diameter_min > s.packing.diameter_max)
      fail_value(key("packing", "diameter_min"), s.packing.diameter_min,
                 fmt::format("must be <= packing.diameter_max = {}", s.packing.diameter_max));
    if (s.push.z_max >= c.height)
      fail_value(key("push", "z_max"), s.push.z_max, fmt::format("must be < container.height = {}", c.height));
  }
};

}  // namespace

Scene parse_scene(std::string_view toml_text, const std::string& source, const std::vector<std::string>& overrides) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}:{}: TOML syntax error: {}", source, e.source().begin.line,
                                  e.source().begin.column, e.description()));
  }
  std::map<std::string, std::string> origins;
  std::vector<std::string> errors;
  apply_overrides(root, overrides, origins, errors);

  Scene scene;
  scene.source = source;
  std::vector<std::string> problems = SceneReader(root, source, std::move(origins)).read(scene);
  errors.insert(errors.end(), problems.begin(), problems.end());
  if (!errors.empty()) throw ConfigError(fmt::format("{}", fmt::join(errors, "\n")));
  return scene;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(fmt::format("{}: cannot read the scene file: {}", path, std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ConfigError(fmt::format("{}: cannot read the scene file", path));
  Scene scene = parse_scene(text.str(), path, overrides);
  // A relative packing file is relative to the scene file's directory.
  if (scene.packing.source != "generate" && std::filesystem::path(scene.packing.source).is_relative())
    scene.packing.source =
        (std::filesystem::path(path).parent_path() / scene.packing.source).lexically_normal().string();
  return scene;
}

}  // namespace granflow
