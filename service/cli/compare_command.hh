// `granflow compare`: compares a session file with a DEM reference
// (../shared/reference/dem/ format; definitions in docs/compare.md). Per DEM
// window (t, t+2] it averages the session frames inside it on the reference
// cells and reports the velocity, phi and stress errors; then the same on the
// fields time-averaged over the windows with t_start >= --from (the primary
// comparison), and the discharge-rate error. A table goes to stdout, JSON to
// --json. Missing windows, too few frames in a window, or grids that do not map
// are errors (exit 65) saying what differs.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace granflow {

/// Options of `granflow compare`.
struct CompareOptions {
  std::string session;             ///< session file (HDF5)
  std::string dem;                 ///< DEM fields file
  std::string discharge;           ///< DEM discharge file; empty: no rate comparison
  /// Another session to compare with instead of the DEM (on the DEM file's
  /// cells and windows, its discharge instead of the DEM's); empty: the DEM.
  std::string against;
  std::string json;                ///< JSON output file; empty: none
  std::string cells;               ///< per-cell table of the overall fields (cell_table()); empty: none
  double from = 5.0;               ///< overall: windows with t_start >= from, tau
  std::optional<double> until;     ///< compare only windows ending at or before this, tau; default: all
  double rate_from = 5.0;          ///< discharge slope fitted over t >= rate_from, tau
  int min_frames = 20;             ///< session frames required in each compared window
};

/// Adds the `compare` subcommand to `app`, filling `options` when parsed.
CLI::App* add_compare_command(CLI::App& app, CompareOptions& options);

/// Runs it: returns 0. Throws DataError (bad files, grids or windows that do not
/// match), UsageError (options selecting nothing), OutputError (--json).
int compare_command(const CompareOptions& options);

}  // namespace granflow
