// Heat map: a FieldSlice drawn as terminal text, z up. In colour, each text
// cell shows two grid cells stacked (the upper-half block U+2580 with the
// upper cell as foreground and the lower one as background), so grid cells
// stay square; plain mode uses one ASCII character per cell from a ramp.
// Colours follow the viridis map (dark purple = low, yellow = high). Cells
// of the pushed plate (FieldSlice::is_solid) are not values: '/' in plain
// mode, neutral grey in colour (a shade glyph where both stacked cells are plate).
#pragma once

#include <string>

#include "granctl/field_slice.hh"
#include "granctl/granctl_options.hh"

namespace granflow::granctl {

/// The value range mapped onto the colour map.
struct ColorScale {
  double low = 0, high = 1;
};

/// phi: fixed [0, 0.7]; speed and pressure: [0, the slice's largest value].
ColorScale scale_for(const FieldSlice& slice, WatchField field);

/// Colors::automatic resolved from the environment: truecolor when
/// COLORTERM is "truecolor" or "24bit", else 256 colours.
Colors resolve_colors(Colors requested);

/// The map inside a frame of box-drawing walls, one string of lines. Cells
/// are averaged in square blocks until it fits `max_columns` x `max_lines`.
std::string render_heat_map(const FieldSlice& slice, const ColorScale& scale, Colors colors, int max_columns,
                            int max_lines);

/// One line naming the plate's glyph, or "" when no cell of `slice` is plate.
std::string render_solid_key(const FieldSlice& slice, Colors colors);

/// One line: `label low [colour bar] high`.
std::string render_legend(const std::string& label, const ColorScale& scale, Colors colors);

}  // namespace granflow::granctl
