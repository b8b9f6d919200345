// `granflow run`: a headless batch run of one scene. Loads and validates the
// scene (with --set overrides), builds the model (coupled from the scene's
// packing, or the continuum alone when discrete.enabled = false), relaxes it to
// the initial equilibrium, then steps to --duration, recording a frame every
// --frame-every tau to the --out session file (frame 0 at t = 0) and, for
// coupled runs, a particle snapshot every --particles-every tau, showing
// progress, and finally writes the --summary-json. --schedule applies timed
// boundary commands; --checkpoint-every writes checkpoints (and one at the
// end); --restore continues a run from a checkpoint instead of a scene file
// (docs/checkpoint.md).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace granflow {

/// Options of `granflow run` (defaults as shown by --help).
struct RunOptions {
  std::string scene;               ///< scene file (TOML); empty with --restore
  std::string restore;             ///< checkpoint to continue from (instead of a scene); empty: none
  double duration = 10.0;          ///< sim time to run to (absolute, also after --restore), tau
  std::string schedule;            ///< boundary command schedule (TOML); empty: none
  double checkpoint_every = 0.0;   ///< sim time between checkpoints, tau; 0 = none
  std::string checkpoint_dir = "checkpoints";  ///< directory of the checkpoints
  std::vector<std::string> sets;   ///< --set section.key=value overrides, in order
  std::string out;                 ///< session file (HDF5); empty: record nothing
  double frame_every = 0.1;        ///< sim time between recorded frames, tau
  double particles_every = 0.0;    ///< sim time between particle snapshots, tau; 0 = none
  std::string summary_json;        ///< summary file; empty: none
  bool quiet = false;              ///< no progress output; log level warn unless --log-level
  std::string log_level = "info";  ///< spdlog level name
  bool log_level_given = false;    ///< --log-level was on the command line
  int threads = 1;                 ///< worker threads of the model (--threads; default all cores)
};

/// The run was stopped by a signal (SIGINT, SIGTERM); exit 128 + signal.
struct Interrupted : std::runtime_error {
  explicit Interrupted(int sig);
  int signal;  ///< the signal number
};

/// Adds the `run` subcommand to `app`, filling `options` when parsed.
CLI::App* add_run_command(CLI::App& app, RunOptions& options);

/// Runs it. Returns 0; failures are exceptions (model/errors.hh, Interrupted),
/// after the summary JSON (if asked for) has been written with the error as status.
int run_command(const RunOptions& options);

}  // namespace granflow
