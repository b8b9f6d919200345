#include "io/packing_file.hh"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>
#include <unordered_set>
#include <vector>

#include <fmt/format.h>

#include "io/text_lines.hh"
#include "model/errors.hh"

namespace granflow {

namespace {

/// Checks a particle against the container and adds it (y wrapped into [0, depth)).
void add_checked(const TextLines& r, const PackingContainer& c, Particles& p, double x, double y, double z, double d,
                 long long id) {
  if (!(d > 0)) r.fail(fmt::format("diameter {} must be > 0", d));
  if (x < 0 || x > c.width || z < 0 || z > c.height)
    r.fail(fmt::format("particle centre ({}, {}, {}) is outside the container (x in [0, {}], z in [0, {}])", x, y, z,
                       c.width, c.height));
  const double rad = d / 2;
  const double cut_left = rad - x, cut_right = x + rad - c.width, cut_base = rad - z;
  const double cut = std::max({cut_left, cut_right, cut_base});
  if (cut > kWallTolerance)
    r.fail(fmt::format("particle at ({}, {}, {}) with diameter {} cuts the {} by {:.4g} d (at most {} d allowed)", x,
                       y, z, d, cut == cut_base ? "base (z = 0)" : cut == cut_left ? "wall x = 0" : "wall x = width",
                       cut, kWallTolerance));
  y -= c.depth * std::floor(y / c.depth);
  if (y >= c.depth) y = 0;
  p.add(x, y, z, d, id);
}

bool blank_or_comment(std::string_view line) {
  const auto words = split_words(line);
  return words.empty() || words[0][0] == '#';
}

Particles parse_plain(TextLines& r, const PackingContainer& c, std::string first) {
  Particles p;
  std::string line = std::move(first);
  bool have = true;
  while (have) {
    std::string_view text(line);
    if (const size_t hash = text.find('#'); hash != std::string_view::npos) text = text.substr(0, hash);
    const auto w = split_words(text);
    if (!w.empty()) {
      if (w.size() != 4) r.fail(fmt::format("expected 4 columns 'x y z diameter', got {}", w.size()));
      add_checked(r, c, p, r.number(w[0], "x"), r.number(w[1], "y"), r.number(w[2], "z"), r.number(w[3], "diameter"),
                  static_cast<long long>(p.size()));
    }
    have = r.next(line);
  }
  return p;
}

/// The line after an ITEM: header, or a message naming what is missing.
std::vector<std::string_view> item_line(TextLines& r, std::string& line, std::string_view item) {
  if (!r.next(line)) r.fail(fmt::format("file ends inside ITEM: {}", item));
  return split_words(line);
}

Particles parse_lammps(TextLines& r, const PackingContainer& c, std::string first) {
  std::string line = std::move(first);
  std::optional<long long> count;
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool have_box = false;
  for (;;) {
    const auto w = split_words(line);
    if (w.size() < 2 || w[0] != "ITEM:") r.fail(fmt::format("expected an 'ITEM:' header, got '{}'", line));
    const std::string item(line.substr(line.find("ITEM:") + 5));
    const auto words = split_words(item);
    if (words.size() >= 1 && words[0] == "TIMESTEP") {
      const auto v = item_line(r, line, "TIMESTEP");
      if (v.size() != 1) r.fail("expected one timestep number");
      r.integer(v[0], "timestep");
    } else if (words.size() >= 3 && words[0] == "NUMBER" && words[1] == "OF" && words[2] == "ATOMS") {
      const auto v = item_line(r, line, "NUMBER OF ATOMS");
      if (v.size() != 1) r.fail("expected one atom count");
      count = r.integer(v[0], "number of atoms");
      if (*count < 0) r.fail("number of atoms must be >= 0");
    } else if (words.size() >= 2 && words[0] == "BOX" && words[1] == "BOUNDS") {
      for (int k = 0; k < 3; ++k) {
        const auto v = item_line(r, line, "BOX BOUNDS");
        if (v.size() < 2) r.fail("expected 'lo hi' box bounds");
        lo[k] = r.number(v[0], "box lo"), hi[k] = r.number(v[1], "box hi");
      }
      have_box = true;
    } else if (words.size() >= 1 && words[0] == "ATOMS") {
      const long header = r.line();
      if (!count) r.fail("ITEM: ATOMS before ITEM: NUMBER OF ATOMS");
      std::map<std::string_view, int> column;
      for (size_t k = 1; k < words.size(); ++k) column[words[k]] = static_cast<int>(k - 1);
      const auto find = [&](std::initializer_list<std::string_view> names) -> std::pair<int, std::string_view> {
        for (auto n : names)
          if (auto it = column.find(n); it != column.end()) return {it->second, n};
        return {-1, ""};
      };
      std::pair<int, std::string_view> pos[3] = {find({"x", "xu", "xs"}), find({"y", "yu", "ys"}),
                                                 find({"z", "zu", "zs"})};
      const auto rad = find({"diameter", "radius"});
      const auto id = find({"id"});
      static const char* axis[3] = {"x", "y", "z"};
      for (int k = 0; k < 3; ++k)
        if (pos[k].first < 0) r.fail_at(header, fmt::format("ITEM: ATOMS has no {} column (x, xu or xs)", axis[k]));
      if (rad.first < 0) r.fail_at(header, "ITEM: ATOMS has no diameter or radius column");
      for (int k = 0; k < 3; ++k)
        if (pos[k].second.back() == 's' && !have_box)
          r.fail_at(header, "scaled coordinates need ITEM: BOX BOUNDS before ITEM: ATOMS");
      const size_t ncol = words.size() - 1;
      Particles p;
      p.reserve(static_cast<size_t>(*count));
      std::unordered_set<long long> ids;
      for (long long a = 0; a < *count; ++a) {
        if (!r.next(line))
          r.fail(fmt::format("file ends after {} of {} atoms (ITEM: NUMBER OF ATOMS)", a, *count));
        const auto v = split_words(line);
        if (v.size() != ncol) r.fail(fmt::format("expected {} columns as in ITEM: ATOMS, got {}", ncol, v.size()));
        double q[3];
        for (int k = 0; k < 3; ++k) {
          q[k] = r.number(v[pos[k].first], axis[k]);
          if (pos[k].second.back() == 's') q[k] = lo[k] + q[k] * (hi[k] - lo[k]);
        }
        double d = r.number(v[rad.first], rad.second);
        if (rad.second == "radius") d *= 2;
        long long pid = a;
        if (id.first >= 0) {
          pid = r.integer(v[id.first], "id");
          if (!ids.insert(pid).second) r.fail(fmt::format("duplicate id {}", pid));
        }
        add_checked(r, c, p, q[0], q[1], q[2], d, pid);
      }
      // Anything after the atoms must be a next snapshot (not read) or blank.
      while (r.next(line)) {
        const auto v = split_words(line);
        if (v.empty()) continue;
        if (v[0] == "ITEM:") break;
        r.fail(fmt::format("more atoms than ITEM: NUMBER OF ATOMS = {}", *count));
      }
      return p;
    } else {
      r.fail(fmt::format("unknown item '{}'", line));
    }
    do {
      if (!r.next(line)) r.fail("file ends before ITEM: ATOMS");
    } while (split_words(line).empty());
  }
}

}  // namespace

Particles parse_packing(std::istream& in, const std::string& source, const PackingContainer& container) {
  TextLines r(in, source);
  std::string line;
  while (r.next(line))
    if (!blank_or_comment(line)) {
      if (split_words(line)[0] == "ITEM:") return parse_lammps(r, container, line);
      return parse_plain(r, container, line);
    }
  if (in.bad()) throw DataError(fmt::format("{}: read error", source));
  throw DataError(fmt::format("{}:{}: no particles in the packing file", source, r.line()));
}

Particles read_packing_file(const std::string& path, const PackingContainer& container) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw DataError(fmt::format("{}: cannot read the packing file: {}", path, std::strerror(errno)));
  return parse_packing(in, path, container);
}

}  // namespace granflow
