// `granflow plot`: draws one field of one session frame as a colour map of the
// x-z slice (averaged over the y layers), axes in d, with a colour bar; the
// principal stresses as short line segments. With --dem, the DEM reference's
// field of the window holding the frame is drawn beside the model's, and the
// model panel is the mean of the session frames in that window
// (docs/cli.md, "granflow plot").
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace granflow {

/// Options of `granflow plot`.
struct PlotOptions {
  std::string session;            ///< session file (HDF5)
  std::string field;              ///< phi, speed, pressure, shear_rate or principal_stress
  std::optional<double> time;     ///< the frame nearest this time, tau
  std::optional<long> frame;      ///< frame index; default (neither): the last frame
  std::string dem;                ///< DEM fields file; empty: the model alone
  std::string out;                ///< PNG file to write
  std::string size;               ///< "WxH" in px; empty: 600 px tall, as wide as the panels need
  std::optional<double> min, max; ///< colour range; default: the values' range
};

/// Adds the `plot` subcommand to `app`, filling `options` when parsed.
CLI::App* add_plot_command(CLI::App& app, PlotOptions& options);

/// Runs it: returns 0. Throws UsageError (bad field or option), DataError (a
/// frame or time the session does not have, bad files), OutputError (the PNG).
int plot_command(const PlotOptions& options);

}  // namespace granflow
