#include "daemon/daemon_options.hh"

#include <cmath>

#include <fmt/format.h>

#include "run/logging.hh"
#include "run/threads_option.hh"
#include "model/errors.hh"

namespace granflow {

void add_daemon_options(CLI::App& app, DaemonOptions& o) {
  CLI::Option* scene =
      app.add_option("--scene", o.scene, "Scene file (TOML, see docs/scene.md); --scene or --restore is required")
          ->check(CLI::ExistingFile);
  CLI::Option* restore = app.add_option("--restore", o.restore,
                                        "Continue from this checkpoint (its scene, state, boundary state and "
                                        "counters; docs/checkpoint.md) instead of a scene file")
                             ->type_name("CKPT.h5")
                             ->excludes(scene);
  scene->excludes(restore);
  app.add_option("--restore-latest", o.restore_latest,
                 "Continue from the newest checkpoint in DIR that reads completely (skipping truncated or corrupt "
                 "ones); the --scene at t = 0 when DIR has none (systemd restarts, docs/deploy.md)")
      ->type_name("DIR")
      ->needs(scene)
      ->excludes(restore);
  app.add_option("--checkpoint-every", o.checkpoint_every,
                 "Write a checkpoint every this much sim time (and one when stopping), tau; 0 = none")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--checkpoint-dir", o.checkpoint_dir, "Directory of the checkpoints, created if missing")
      ->capture_default_str()
      ->type_name("DIR");
  app.add_option("--set", o.sets, "Override a scene key, e.g. --set orifice.open=false (repeatable)")
      ->type_name("SECTION.KEY=VALUE")
      ->allow_extra_args(false);
  app.add_option("--unit", o.unit, "Name of this silo in the topic names rt/granflow/<unit>/...")
      ->capture_default_str();
  app.add_option("--domain", o.domain, "DDS domain id (0..232)")->capture_default_str();
  add_threads_option(app, o.threads);
  app.add_option("--pace", o.pace,
                 "realtime (1 tau = sqrt(D / 9.81) s), max (as fast as possible) or a factor of real time")
      ->capture_default_str()
      ->type_name("realtime|max|FACTOR");
  app.add_option("--bead-diameter", o.bead_diameter, "Bead diameter D, metres (sets the real-time clock)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--fields-hz", o.fields_hz, "FieldFrames per wall second while a reader is matched")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 1000.0));
  app.add_option("--status-hz", o.status_hz, "Status and BoundaryState samples per wall second")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 1000.0));
  app.add_option("--dds-config", o.dds_config, "DDS transports (TOML [dds] table, docs/dds.md); default: this host only")
      ->type_name("FILE.toml")
      ->check(CLI::ExistingFile);
  app.add_option("--duration", o.duration, "Stop after this sim time, tau (default: run until SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--record", o.record,
                 "Record the session to this HDF5 file (SWMR; frames, commands, status, state; docs/session.md)")
      ->type_name("PATH.h5");
  app.add_option("--record-hz", o.record_hz, "Recorded frames per wall second (default: --fields-hz)")
      ->check(CLI::Range(0.01, 1000.0));
  app.add_option("--record-particles-every", o.record_particles_every,
                 "Particle snapshot (H5MD) every this much sim time, tau; 0 = none")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--record-max-mb", o.record_max_mb,
                 "Start the next file (PATH-001.h5, ...) once a file passes this size, MB; 0 = no limit")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--record-max-seconds", o.record_max_seconds,
                 "Start the next file after this many wall seconds per file; 0 = no limit")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--metrics", o.metrics,
                 "Serve Prometheus metrics at http://HOST:PORT/metrics (PORT alone: on 127.0.0.1); default: off")
      ->type_name("HOST:PORT");
  app.add_option("--log-level", o.log_level, "Log level of all subsystems")
      ->capture_default_str()
      ->check(CLI::IsMember(log_level_names()));
}

double pace_factor(const std::string& pace) {
  if (pace == "realtime") return 1.0;
  if (pace == "max") return 0.0;
  size_t used = 0;
  double factor = NAN;
  try {
    factor = std::stod(pace, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != pace.size() || !std::isfinite(factor) || factor <= 0)
    throw UsageError(fmt::format("--pace '{}': expected realtime, max or a positive factor of real time", pace));
  return factor;
}

double seconds_per_tau(double bead_diameter) { return std::sqrt(bead_diameter / 9.81); }

}  // namespace granflow
