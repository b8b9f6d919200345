// DaemonOptions: granflowd's command line (CLI11), and the pace it asks for.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace granflow {

struct DaemonOptions {
  std::string scene;                ///< scene TOML file; empty with --restore
  std::string restore;              ///< checkpoint to continue from instead of the scene's t = 0
  std::string restore_latest;       ///< directory: continue from its newest complete checkpoint, else the scene
  double checkpoint_every = 0;      ///< sim time between checkpoints, tau; 0 = none
  std::string checkpoint_dir = "checkpoints";  ///< directory of the checkpoints
  std::vector<std::string> sets;    ///< --set SECTION.KEY=VALUE overrides
  std::string unit = "silo";        ///< the silo's name in the topic names
  int domain = 0;                   ///< DDS domain id
  int threads = 1;                  ///< worker threads of the model (--threads; default all cores)
  std::string pace = "realtime";    ///< realtime | max | FACTOR
  double bead_diameter = 1e-3;      ///< m: maps tau to seconds, tau = sqrt(D / 9.81) s
  double fields_hz = 10;            ///< FieldFrames per wall second (while a reader is matched)
  double status_hz = 1;             ///< Status (and BoundaryState) per wall second
  std::string dds_config;           ///< TOML file with a [dds] table (docs/dds.md); "" = loopback only
  std::optional<double> duration;   ///< stop after this sim time, tau (scripted runs)
  std::string log_level = "info";
  std::string metrics;              ///< HOST:PORT (or PORT, on 127.0.0.1) of the Prometheus /metrics; "" = off

  // Recording (docs/session.md, "granflowd recordings"); off without --record.
  std::string record;                       ///< first file of the recording, e.g. run.h5; "" = none
  std::optional<double> record_hz;          ///< frames per wall second; default fields_hz
  double record_particles_every = 0;        ///< tau of sim time between particle snapshots; 0 = none
  double record_max_mb = 0;                 ///< roll over past this file size, MB; 0 = no limit
  double record_max_seconds = 0;            ///< roll over after this wall time per file, s; 0 = no limit
};

/// Adds the options to `app`, bound to `o`.
void add_daemon_options(CLI::App& app, DaemonOptions& o);

/// The requested real-time factor of `pace`: 1 for "realtime", 0 for "max"
/// (as fast as possible), FACTOR (> 0, finite) otherwise. Throws UsageError.
double pace_factor(const std::string& pace);

/// Wall seconds per tau for beads of `diameter` metres: sqrt(D / 9.81).
double seconds_per_tau(double bead_diameter);

}  // namespace granflow
