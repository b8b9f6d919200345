// Draws `granflow plot` pictures with cairo: one or more x-z slices side by
// side on a common scale (axes in d, x across, z up), a colour map (viridis)
// of the field with one shared colour bar, or for principal_stress short line
// segments along the major (black) and minor (blue; red if tensile) principal
// directions, of length proportional to the stress, with a scale segment in
// place of the colour bar. Cells without material are left white; cells
// inside the pushed plate (Slice::solid) are filled a neutral grey.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "cli/plot_fields.hh"

namespace granflow {

/// One slice to draw and the heading above it.
struct PlotPanel {
  std::string heading;
  Slice slice;
};

struct PlotLayout {
  int width = 800, height = 600;  ///< picture size, px
  std::string title;              ///< the line at the top
  std::optional<double> min, max; ///< colour range; default: the values' range over all panels
};

/// Picture width (px) at which `panels`, drawn `height` px tall, fill it: the
/// default of `granflow plot` (at least 480, at most 1800; a wide domain is then
/// scaled down to fit).
int fitted_width(const std::vector<PlotPanel>& panels, int height);

/// The colour range used for `panels` (the layout's min/max where given).
std::pair<double, double> colour_range(const std::vector<PlotPanel>& panels, const PlotLayout& layout);

/// Draws the panels and writes a PNG to `path`. Throws OutputError if the file
/// cannot be written, UsageError if the picture is too small for its panels.
void render_plot(const std::vector<PlotPanel>& panels, PlotField field, const PlotLayout& layout,
                 const std::string& path);

}  // namespace granflow
