#include "granctl/heat_map.hh"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>

namespace granflow::granctl {

namespace {

struct Rgb {
  int r, g, b;
};

/// Viridis at 0, 1/8, ..., 1.
constexpr std::array<Rgb, 9> viridis{{{68, 1, 84},
                                      {71, 44, 122},
                                      {59, 81, 139},
                                      {44, 113, 142},
                                      {33, 144, 141},
                                      {39, 173, 129},
                                      {92, 200, 99},
                                      {170, 220, 50},
                                      {253, 231, 37}}};

constexpr const char* ramp = " .:-=+*#%@";  ///< plain mode, low to high
/// The pushed plate's cells: plain mode's hatching (not in the ramp), and in
/// colour a neutral grey (viridis has none), a shade glyph where both stacked cells are plate.
constexpr char solid_char = '/';
constexpr const char* solid_glyph = "\u2592";
constexpr Rgb solid_light{170, 170, 170}, solid_dark{90, 90, 90};

double unit_value(double v, const ColorScale& s) {
  if (!(s.high > s.low)) return 0;
  return std::clamp((v - s.low) / (s.high - s.low), 0.0, 1.0);
}

Rgb color_at(double t) {
  const double x = t * (viridis.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(x), viridis.size() - 2);
  const double f = x - i;
  const Rgb a = viridis[i], b = viridis[i + 1];
  return {static_cast<int>(std::lround(a.r + f * (b.r - a.r))), static_cast<int>(std::lround(a.g + f * (b.g - a.g))),
          static_cast<int>(std::lround(a.b + f * (b.b - a.b)))};
}

/// The escape sequence setting the foreground (or background) to `c`.
std::string color_code(const Rgb& c, bool background, Colors colors) {
  if (colors == Colors::truecolor) return fmt::format("\x1b[{};2;{};{};{}m", background ? 48 : 38, c.r, c.g, c.b);
  const auto level = [](int v) { return static_cast<int>(std::lround(v / 255.0 * 5)); };
  return fmt::format("\x1b[{};5;{}m", background ? 48 : 38, 16 + 36 * level(c.r) + 6 * level(c.g) + level(c.b));
}

char ramp_char(double v, const ColorScale& s) {
  if (std::isnan(v)) return ' ';
  const int n = static_cast<int>(std::strlen(ramp));
  return ramp[std::min(n - 1, static_cast<int>(unit_value(v, s) * n))];
}

/// `slice` averaged over blocks of `f` x `f` cells (NaN cells ignored; a block of NaN stays NaN).
FieldSlice coarsened(const FieldSlice& slice, std::size_t f) {
  if (f <= 1) return slice;
  FieldSlice out = slice;
  out.nx = (slice.nx + f - 1) / f;
  out.nz = (slice.nz + f - 1) / f;
  out.h = slice.h * f;
  out.values.assign(out.nx * out.nz, 0.0);
  out.solid.assign(out.nx * out.nz, 0.0);
  for (std::size_t K = 0; K < out.nz; ++K)
    for (std::size_t I = 0; I < out.nx; ++I) {
      double sum = 0, solid = 0;
      int n = 0, cells = 0;
      for (std::size_t k = K * f; k < std::min(slice.nz, (K + 1) * f); ++k)
        for (std::size_t i = I * f; i < std::min(slice.nx, (I + 1) * f); ++i) {
          ++cells;
          solid += slice.solid.empty() ? 0.0 : slice.solid[k * slice.nx + i];
          if (const double v = slice.at(i, k); !std::isnan(v)) {
            sum += v;
            ++n;
          }
        }
      out.solid[K * out.nx + I] = solid / cells;
      out.values[K * out.nx + I] =
          n && !out.is_solid(I, K) ? sum / n : std::numeric_limits<double>::quiet_NaN();
    }
  return out;
}

std::size_t ceil_div(std::size_t a, std::size_t b) { return (a + b - 1) / b; }

}  // namespace

ColorScale scale_for(const FieldSlice& slice, WatchField field) {
  if (field == WatchField::phi) return {0.0, 0.7};
  double high = 0;
  for (const double v : slice.values)
    if (std::isfinite(v)) high = std::max(high, v);
  return {0.0, high > 0 ? high : 1e-6};
}

Colors resolve_colors(Colors requested) {
  if (requested != Colors::automatic) return requested;
  const char* colorterm = std::getenv("COLORTERM");
  if (colorterm && (std::strcmp(colorterm, "truecolor") == 0 || std::strcmp(colorterm, "24bit") == 0))
    return Colors::truecolor;
  return Colors::ansi256;
}

std::string render_heat_map(const FieldSlice& slice, const ColorScale& scale, Colors colors, int max_columns,
                            int max_lines) {
  const bool plain = colors == Colors::plain;
  const std::size_t columns = std::max(4, max_columns - 2), lines = std::max(2, max_lines);  // 2: the walls
  const std::size_t rows_per_line = plain ? 1 : 2;
  const std::size_t f = std::max<std::size_t>({1, ceil_div(slice.nx, columns), ceil_div(slice.nz, rows_per_line * lines)});
  const FieldSlice s = coarsened(slice, f);

  std::string out;
  const std::size_t text_lines = ceil_div(s.nz, rows_per_line);
  for (std::size_t l = 0; l < text_lines; ++l) {
    const std::size_t lower = (text_lines - 1 - l) * rows_per_line;  // grid row drawn in this line's lower half
    out += "\u2502";
    for (std::size_t i = 0; i < s.nx; ++i) {
      if (plain) {
        out += s.is_solid(i, lower) ? solid_char : ramp_char(s.at(i, lower), scale);
        continue;
      }
      const bool has_above = lower + 1 < s.nz;
      const bool solid_below = s.is_solid(i, lower), solid_above = has_above && s.is_solid(i, lower + 1);
      if (solid_below && solid_above) {
        out += color_code(solid_light, false, colors) + color_code(solid_dark, true, colors) + solid_glyph + "\x1b[0m";
        continue;
      }
      // A half's colour: the plate's grey, the value's, or none (empty).
      const auto half = [&](bool exists, bool solid, double v) -> std::optional<Rgb> {
        if (!exists || (!solid && std::isnan(v))) return std::nullopt;
        return solid ? solid_light : color_at(unit_value(v, scale));
      };
      const std::optional<Rgb> below = half(true, solid_below, s.at(i, lower));
      const std::optional<Rgb> above = half(has_above, solid_above, has_above ? s.at(i, lower + 1) : 0.0);
      if (!above && !below) {
        out += ' ';
      } else if (!above) {  // lower half block in the lower cell's colour
        out += color_code(*below, false, colors) + "\u2584\x1b[0m";
      } else if (!below) {
        out += color_code(*above, false, colors) + "\u2580\x1b[0m";
      } else {
        out += color_code(*above, false, colors) + color_code(*below, true, colors) + "\u2580\x1b[0m";
      }
    }
    out += "\u2502\n";
  }
  out += "\u2514";
  for (std::size_t i = 0; i < s.nx; ++i) out += "\u2500";
  out += "\u2518\n";
  if (f > 1) out += fmt::format("(blocks of {} x {} cells averaged to fit)\n", f, f);
  return out;
}

std::string render_solid_key(const FieldSlice& slice, Colors colors) {
  bool any = false;
  for (std::size_t k = 0; k < slice.nz && !any; ++k)
    for (std::size_t i = 0; i < slice.nx && !any; ++i) any = slice.is_solid(i, k);
  if (!any) return "";
  const std::string glyph = colors == Colors::plain ? std::string(1, solid_char)
                                                    : color_code(solid_light, false, colors) +
                                                          color_code(solid_dark, true, colors) + solid_glyph + "\x1b[0m";
  return glyph + " the pushed plate (solid, no material)\n";
}

std::string render_legend(const std::string& label, const ColorScale& scale, Colors colors) {
  std::string bar;
  constexpr int width = 24;
  for (int c = 0; c < width; ++c) {
    const double t = (c + 0.5) / width;
    if (colors == Colors::plain) bar += ramp_char(scale.low + t * (scale.high - scale.low), scale);
    else bar += color_code(color_at(t), false, colors) + "\u2588";
  }
  if (colors != Colors::plain) bar += "\x1b[0m";
  return fmt::format("{} {:.3g} {} {:.3g}\n", label, scale.low, bar, scale.high);
}

}  // namespace granflow::granctl
