// granflowd: the granflow service. Steps the coupled model of one silo at
// (near) real time, takes boundary commands over DDS and publishes fields,
// boundary state and status for control dashboards (DESIGN.md §4, docs/daemon.md).
//
//   deploy/netns-launch build/bin/granflowd --scene config/silo_seed.toml
//   deploy/netns-launch build/bin/granflowd --restore checkpoints/checkpoint_step000012345_t20.0004.h5
//
//   deploy/netns-launch build/bin/granflowd --scene config/silo_seed.toml --record run.h5
//   deploy/netns-launch build/bin/granflowd --scene config/silo_seed.toml --restore-latest ckpt --checkpoint-every 10
//       --checkpoint-dir ckpt --metrics 127.0.0.1:9464   (under systemd: deploy/systemd/granflowd@.service)
//
// Exit codes (model/errors.hh): 0 after SIGINT/SIGTERM or --duration, 64
// usage, 65 bad data file, 70 software / failed initial equilibrium, 74 io,
// 78 bad scene or DDS config.
#include <atomic>
#include <csignal>
#include <exception>
#include <sstream>

#include <CLI/CLI.hpp>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include "run/logging.hh"
#include "run/checkpoints.hh"
#include "daemon/daemon.hh"
#include "daemon/daemon_options.hh"
#include "daemon/latest_checkpoint.hh"
#include "dds/shm_cleanup.hh"
#include "dds/transport_config.hh"
#include "io/hdf5_abandon.hh"
#include "io/scene_file.hh"
#include "model/errors.hh"

namespace {

std::atomic<bool> g_stop{false};

/// The first SIGINT/SIGTERM asks the daemon to stop after the current step;
/// the handler then steps aside, so a second one ends the process at once.
void on_signal(int sig) {
  g_stop.store(true);
  std::signal(sig, SIG_DFL);
}

void report(const std::exception& e) {
  std::istringstream lines(e.what());
  for (std::string line; std::getline(lines, line);) granflow::logger("daemon")->error("{}", line);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "granflowd: the granflow service. Steps one silo's model at the requested pace, takes boundary commands over "
      "DDS (rt/granflow/<unit>/cmd/boundary) and publishes acks, boundary state, fields and status (DEM units: d, "
      "tau)."};
  app.set_version_flag("--version", GRANFLOW_VERSION);
  granflow::DaemonOptions o;
  granflow::add_daemon_options(app, o);
  app.footer(
      "Run it inside a private network namespace unless a --dds-config names the plant network:\n"
      "  deploy/netns-launch build/bin/granflowd --scene config/silo_seed.toml\n"
      "Stop with SIGINT or SIGTERM (exit 0). See docs/daemon.md.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 64;
  }

  int rc = 0;
  try {
    granflow::setup_logging(o.log_level);
    granflow::pace_factor(o.pace);  // a bad --pace is a usage error before anything starts
    auto log = granflow::logger("daemon");
    if (o.scene.empty() == o.restore.empty()) throw granflow::UsageError("give --scene FILE.toml or --restore CKPT.h5");
    granflow::RestoredRun restored;
    std::string restored_from = o.restore;
    if (!o.restore.empty()) restored = granflow::restore_run(o.restore, o.sets);
    if (!o.restore_latest.empty()) {
      if (auto latest = granflow::restore_latest(o.restore_latest, o.sets)) {
        restored = std::move(latest->run);
        restored_from = latest->path;
        log->info("--restore-latest: continuing from {} at t = {:.6g} tau ({} newer skipped)", latest->path,
                  restored.model->time(), latest->skipped.size());
      }
    }
    const granflow::Scene scene = restored.model ? restored.scene : granflow::load_scene(o.scene, o.sets);
    log->info("scene '{}' from {}{}", scene.name, restored.model ? restored_from : o.scene,
              o.sets.empty() ? "" : fmt::format(" with --set {}", fmt::join(o.sets, ", ")));
    granflow::dds::TransportConfig transport;
    if (!o.dds_config.empty()) transport = granflow::dds::read_transport_config(o.dds_config);
    granflow::dds::validate(transport);

    const granflow::dds::ShmCleanup shm = granflow::dds::clean_stale_shared_memory();
    if (shm.segments > 0)
      granflow::logger("dds")->info("removed {} stale shared-memory segments from /dev/shm", shm.segments);

    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    // A file-size limit (RLIMIT_FSIZE) makes a write fail with EFBIG instead of
    // killing the service: the recording reports it and the model carries on.
    std::signal(SIGXFSZ, SIG_IGN);
    {
      granflow::Daemon daemon(o, scene, transport, std::move(restored.model));
      daemon.run(g_stop);
    }
    log->info("stopped cleanly");
    rc = 0;
  } catch (const std::exception& e) {
    report(e);
    rc = granflow::exit_code(e);
  }
  // A file whose close failed is leaked, and HDF5's cleanup at exit would retry it (io/hdf5_abandon.hh).
  granflow::exit_without_hdf5_cleanup_if_leaked(rc, [] { spdlog::shutdown(); });
  return rc;
}
