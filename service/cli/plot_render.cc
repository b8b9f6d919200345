#include "cli/plot_render.hh"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>

#include <cairo.h>
#include <fmt/format.h>

#include "model/errors.hh"
#include "model/verify.hh"

namespace granflow {

namespace {

// Layout in px.
constexpr double kTitleBand = 34;   // overall title
constexpr double kHeadingBand = 22; // panel headings
constexpr double kLeftMargin = 58;  // z axis ticks and label, per panel
constexpr double kBottomMargin = 48;
constexpr double kTopPad = 6;
constexpr double kPanelGap = 16;
constexpr double kBarArea = 120;    // colour bar (or stress scale) at the right
constexpr double kBarWidth = 18;
constexpr double kFont = 13;

using Rgb = std::array<double, 3>;
/// Cells inside the pushed plate: a neutral grey, outside viridis and darker than principal_stress's material grey.
constexpr Rgb kSolidGrey{0.55, 0.55, 0.55};

/// viridis at 0, 0.1, ..., 1.
constexpr std::array<Rgb, 11> kViridis{{{0.267, 0.005, 0.329},
                                        {0.283, 0.141, 0.458},
                                        {0.254, 0.265, 0.530},
                                        {0.207, 0.372, 0.553},
                                        {0.164, 0.471, 0.558},
                                        {0.128, 0.567, 0.551},
                                        {0.135, 0.659, 0.518},
                                        {0.267, 0.749, 0.441},
                                        {0.478, 0.821, 0.318},
                                        {0.741, 0.873, 0.150},
                                        {0.993, 0.906, 0.144}}};

Rgb viridis(double t) {
  t = std::clamp(t, 0.0, 1.0) * 10;
  const int i = std::min(9, int(t));
  const double f = t - i;
  Rgb c;
  for (int q = 0; q < 3; ++q) c[q] = (1 - f) * kViridis[i][q] + f * kViridis[i + 1][q];
  return c;
}

/// A round step (1, 2 or 5 times a power of ten) giving at most `count` intervals over `span`.
double nice_step(double span, int count) {
  if (!(span > 0)) return 1;
  const double raw = span / count, power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * power >= raw) return m * power;
  return 10 * power;
}

std::string tick_label(double v, double step) {
  if (std::abs(v) < 1e-9 * step) v = 0;
  const int decimals = std::max(0, -int(std::floor(std::log10(step) + 1e-9)));
  return fmt::format("{:.{}f}", v, decimals);
}

struct Cairo {
  cairo_surface_t* surface = nullptr;
  cairo_t* cr = nullptr;
  Cairo(int w, int h) {
    surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
    cr = cairo_create(surface);
  }
  ~Cairo() {
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
  }
};

enum class Align { left, centre, right };

void text(cairo_t* cr, double x, double y, const std::string& s, Align align, double size = kFont,
          bool vertical = false) {
  cairo_set_font_size(cr, size);
  cairo_text_extents_t e;
  cairo_text_extents(cr, s.c_str(), &e);
  const double shift = align == Align::left ? 0 : align == Align::centre ? -0.5 * e.x_advance : -e.x_advance;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  if (vertical) cairo_rotate(cr, -M_PI / 2);
  cairo_move_to(cr, shift, 0.35 * size);  // y is the text's vertical middle
  cairo_show_text(cr, s.c_str());
  cairo_restore(cr);
}

/// Panel placement: the plot area's top-left corner and px per d.
struct Frame {
  double x0 = 0, y0 = 0, scale = 0;
  double px(double x) const { return x0 + x * scale; }
  double pz(double z, double height) const { return y0 + (height - z) * scale; }
};

double largest_stress(const std::vector<PlotPanel>& panels) {
  double m = 0;
  for (const PlotPanel& p : panels)
    for (size_t c = 0; c < p.slice.sxx.size(); ++c) {
      if (!std::isfinite(p.slice.sxx[c])) continue;
      const PrincipalStress s = principal_stress(p.slice.sxx[c], p.slice.szz[c], p.slice.sxz[c]);
      m = std::max({m, std::abs(s.major), std::abs(s.minor)});
    }
  return m;
}

void draw_axes(cairo_t* cr, const Frame& f, const Slice& s, double step) {
  const double w = s.width(), h = s.height();
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.5);
  cairo_rectangle(cr, f.px(0), f.pz(h, h), w * f.scale, h * f.scale);
  cairo_stroke(cr);
  cairo_set_line_width(cr, 1);
  for (double x = 0; x <= w + 1e-9; x += step) {
    cairo_move_to(cr, f.px(x), f.pz(0, h));
    cairo_line_to(cr, f.px(x), f.pz(0, h) + 5);
    cairo_stroke(cr);
    text(cr, f.px(x), f.pz(0, h) + 15, tick_label(x, step), Align::centre);
  }
  for (double z = 0; z <= h + 1e-9; z += step) {
    cairo_move_to(cr, f.px(0), f.pz(z, h));
    cairo_line_to(cr, f.px(0) - 5, f.pz(z, h));
    cairo_stroke(cr);
    text(cr, f.px(0) - 8, f.pz(z, h), tick_label(z, step), Align::right);
  }
  text(cr, f.px(0.5 * w), f.pz(0, h) + 35, "x (d)", Align::centre);
  text(cr, f.px(0) - kLeftMargin + 12, f.pz(0.5 * h, h), "z (d)", Align::centre, kFont, true);
}

void draw_cells(cairo_t* cr, const Frame& f, const Slice& s, double lo, double hi, bool colour) {
  const double span = hi > lo ? hi - lo : 1;
  // Cell edges on whole pixels, without antialiasing, so no seam shows between cells.
  cairo_save(cr);
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  for (int k = 0; k < s.nz; ++k)
    for (int i = 0; i < s.nx; ++i) {
      const size_t cell = size_t(k) * s.nx + i;
      const double v = s.value[cell];
      const bool solid = !s.solid.empty() && s.solid[cell];
      if (!std::isfinite(v) && !solid) continue;
      const Rgb c = solid ? kSolidGrey : colour ? viridis((v - lo) / span) : Rgb{0.88, 0.88, 0.88};
      cairo_set_source_rgb(cr, c[0], c[1], c[2]);
      const double x0 = std::round(f.px(i * s.cell)), x1 = std::round(f.px((i + 1) * s.cell));
      const double z0 = std::round(f.pz((k + 1) * s.cell, s.height())), z1 = std::round(f.pz(k * s.cell, s.height()));
      cairo_rectangle(cr, x0, z0, x1 - x0, z1 - z0);
      cairo_fill(cr);
    }
  cairo_restore(cr);
}

/// Half-length of the segment of the largest stress, px.
double segment_half_length(const Frame& f, const Slice& s) { return 0.45 * s.cell * f.scale; }

void draw_segments(cairo_t* cr, const Frame& f, const Slice& s, double largest) {
  if (!(largest > 0)) return;
  const double half = segment_half_length(f, s);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  for (int k = 0; k < s.nz; ++k)
    for (int i = 0; i < s.nx; ++i) {
      const size_t c = size_t(k) * s.nx + i;
      if (!std::isfinite(s.sxx[c])) continue;
      const PrincipalStress p = principal_stress(s.sxx[c], s.szz[c], s.sxz[c]);
      const double cx = f.px((i + 0.5) * s.cell), cz = f.pz((k + 0.5) * s.cell, s.height());
      auto segment = [&](double value, double angle, bool major) {
        const double l = half * std::abs(value) / largest;
        if (value < 0)
          cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);  // tensile
        else if (major)
          cairo_set_source_rgb(cr, 0, 0, 0);
        else
          cairo_set_source_rgb(cr, 0.1, 0.3, 0.9);
        cairo_set_line_width(cr, major ? 2.0 : 1.5);
        // Picture y grows downwards: the angle from +x towards +z is drawn as -angle.
        const double dx = l * std::cos(angle), dy = -l * std::sin(angle);
        cairo_move_to(cr, cx - dx, cz - dy);
        cairo_line_to(cr, cx + dx, cz + dy);
        cairo_stroke(cr);
      };
      segment(p.major, p.angle, true);
      segment(p.minor, p.angle + M_PI / 2, false);
    }
}

void draw_colour_bar(cairo_t* cr, double x, double top, double height, double lo, double hi,
                     const std::string& unit) {
  const int bands = 200;
  for (int b = 0; b < bands; ++b) {
    const Rgb c = viridis((b + 0.5) / bands);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    cairo_rectangle(cr, x, top + height * (1 - double(b + 1) / bands) - 0.5, kBarWidth, height / bands + 1);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x, top, kBarWidth, height);
  cairo_stroke(cr);
  if (!(hi > lo)) {
    text(cr, x + kBarWidth + 6, top + 0.5 * height, tick_label(lo, 1e-3 * std::max(1.0, std::abs(lo))), Align::left);
  } else {
    const double step = nice_step(hi - lo, 5);
    for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step) {
      const double y = top + height * (1 - (v - lo) / (hi - lo));
      cairo_move_to(cr, x + kBarWidth, y);
      cairo_line_to(cr, x + kBarWidth + 4, y);
      cairo_stroke(cr);
      text(cr, x + kBarWidth + 7, y, tick_label(v, step), Align::left);
    }
  }
  if (!unit.empty()) text(cr, x + 0.5 * kBarWidth, top - 12, unit, Align::centre);
}

void draw_stress_scale(cairo_t* cr, double x, double top, double half_length, double largest,
                       const std::string& unit) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, x, top + 4, "segment length:", Align::left, 12);
  cairo_set_line_width(cr, 2);
  cairo_move_to(cr, x, top + 24);
  cairo_line_to(cr, x + 2 * half_length, top + 24);
  cairo_stroke(cr);
  text(cr, x, top + 42, fmt::format("= {:.3g} {}", largest, unit), Align::left, 12);
  cairo_move_to(cr, x, top + 66);
  cairo_line_to(cr, x + 18, top + 66);
  cairo_stroke(cr);
  text(cr, x + 24, top + 66, "major", Align::left, 12);
  cairo_set_source_rgb(cr, 0.1, 0.3, 0.9);
  cairo_set_line_width(cr, 1.5);
  cairo_move_to(cr, x, top + 84);
  cairo_line_to(cr, x + 18, top + 84);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, x + 24, top + 84, "minor", Align::left, 12);
  cairo_set_source_rgb(cr, 0.85, 0.1, 0.1);
  cairo_move_to(cr, x, top + 102);
  cairo_line_to(cr, x + 18, top + 102);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, x + 24, top + 102, "tensile", Align::left, 12);
  text(cr, x, top + 124, "(compressive +)", Align::left, 11);
}

}  // namespace

int fitted_width(const std::vector<PlotPanel>& panels, int height) {
  const int n = int(panels.size());
  double domain_w = 0, domain_h = 0;
  for (const PlotPanel& p : panels) domain_w = std::max(domain_w, p.slice.width()), domain_h = std::max(domain_h, p.slice.height());
  if (!(domain_w > 0) || !(domain_h > 0)) return 800;
  const double scale = (height - kTitleBand - kHeadingBand - kTopPad - kBottomMargin) / domain_h;
  const double width = n * (kLeftMargin + domain_w * scale) + (n - 1) * kPanelGap + kBarArea + 8;
  return std::clamp(int(std::ceil(width)), 480, 1800);
}

std::pair<double, double> colour_range(const std::vector<PlotPanel>& panels, const PlotLayout& layout) {
  double lo = INFINITY, hi = -INFINITY;
  for (const PlotPanel& p : panels)
    for (double v : p.slice.value)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (layout.min) lo = *layout.min;
  if (layout.max) hi = *layout.max;
  return {lo + 0.0, hi + 0.0};  // + 0.0: no "-0" in labels
}

void render_plot(const std::vector<PlotPanel>& panels, PlotField field, const PlotLayout& layout,
                 const std::string& path) {
  const int n = int(panels.size());
  double domain_w = 0, domain_h = 0;
  for (const PlotPanel& p : panels) domain_w = std::max(domain_w, p.slice.width()), domain_h = std::max(domain_h, p.slice.height());
  const double avail_w = (layout.width - kBarArea - n * kLeftMargin - (n - 1) * kPanelGap - 8) / n;
  const double avail_h = layout.height - kTitleBand - kHeadingBand - kTopPad - kBottomMargin;
  if (avail_w < 40 || avail_h < 40 || !(domain_w > 0) || !(domain_h > 0))
    throw UsageError(fmt::format("--size {}x{}: too small for {} panel(s)", layout.width, layout.height, n));
  const double scale = std::min(avail_w / domain_w, avail_h / domain_h);
  VERIFY(scale > 0, "plot scale");
  const double step = nice_step(std::max(domain_w, domain_h), 6);

  Cairo c(layout.width, layout.height);
  cairo_t* cr = c.cr;
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  text(cr, 0.5 * layout.width, 0.5 * kTitleBand, layout.title, Align::centre, 15);

  const auto [lo, hi] = colour_range(panels, layout);
  const bool segments = field == PlotField::principal_stress;
  const double largest = segments ? largest_stress(panels) : 0;
  const double plot_top = kTitleBand + kHeadingBand + kTopPad;
  double x = kLeftMargin;
  Frame first;
  for (int p = 0; p < n; ++p) {
    const Slice& s = panels[p].slice;
    Frame f{x, plot_top + (domain_h - s.height()) * scale, scale};
    if (p == 0) first = f;
    draw_cells(cr, f, s, lo, hi, !segments);
    if (segments) draw_segments(cr, f, s, largest);
    draw_axes(cr, f, s, step);
    cairo_set_source_rgb(cr, 0, 0, 0);
    text(cr, f.px(0.5 * s.width()), plot_top - 0.5 * kHeadingBand - 2, panels[p].heading, Align::centre);
    x += s.width() * scale + kPanelGap + kLeftMargin;
  }
  const double bar_x = x - kLeftMargin + 8;
  if (segments)
    draw_stress_scale(cr, bar_x, plot_top + 10, segment_half_length(first, panels[0].slice), largest,
                      plot_field_unit(field));
  else
    draw_colour_bar(cr, bar_x, plot_top + 16, std::max(40.0, domain_h * scale - 16), lo, hi,
                    plot_field_unit(field));

  cairo_surface_flush(c.surface);
  const cairo_status_t status = cairo_surface_write_to_png(c.surface, path.c_str());
  if (status != CAIRO_STATUS_SUCCESS)
    throw OutputError(fmt::format("{}: cannot write the PNG: {}", path, cairo_status_to_string(status)));
}

}  // namespace granflow
