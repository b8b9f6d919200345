// granreplay: replays a recorded session (docs/granreplay.md) onto the very
// topics a live granflowd serves, so granctl and dashboards show it as they
// would the daemon (Status health "replay"); and summarises a session file.
//
// Examples (a recording of unit "silo", this machine, a private network namespace):
//   deploy/netns-launch build/bin/granreplay play run.h5 --rate 2 --loop
//   deploy/netns-launch --join PID build/bin/granctl replay seek 12.5   # PID: granreplay's
//   build/bin/granreplay info run.h5
//
// Exit codes (model/errors.hh): 0 played to the end / quit / stopped by
// SIGINT or SIGTERM, or info printed; 64 usage; 65 a missing, non-HDF5,
// truncated or otherwise unreadable session file; 78 bad --dds-config; 70 other.
#include <atomic>
#include <csignal>
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "daemon/daemon_options.hh"
#include "dds/participant.hh"
#include "dds/transport_config.hh"
#include "granreplay/player.hh"
#include "granreplay/recording.hh"
#include "granreplay/replay_options.hh"
#include "granreplay/session_info.hh"
#include "model/errors.hh"

namespace {

std::atomic<bool> g_stop{false};

/// The first SIGINT/SIGTERM stops the replay after the current sample; a second one ends the process at once.
void on_signal(int sig) {
  g_stop.store(true);
  std::signal(sig, SIG_DFL);
}

int play(granflow::granreplay::PlayOptions& o) {
  granflow::granreplay::finish_play_options(o);
  granflow::dds::TransportConfig transport;
  if (!o.dds_config.empty()) transport = granflow::dds::read_transport_config(o.dds_config);
  granflow::dds::validate(transport);
  const granflow::granreplay::Recording recording(o.session);
  granflow::dds::route_dds_log_to_stderr();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  granflow::granreplay::Player player(recording, o, transport);
  return player.run(g_stop);
}

int info(const granflow::granreplay::InfoOptions& o) {
  if (o.bead_diameter && !(*o.bead_diameter > 0 && std::isfinite(*o.bead_diameter)))
    throw granflow::UsageError("--bead-diameter: must be a positive number of metres");
  const granflow::granreplay::Recording recording(o.session);
  const double d = o.bead_diameter ? *o.bead_diameter : recording.bead_diameter().value_or(1e-3);
  const std::string text = granflow::granreplay::session_info(recording, granflow::seconds_per_tau(d));
  std::fwrite(text.data(), 1, text.size(), stdout);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"granreplay: replay a recorded granflow session onto the live topics (fields, status, "
               "state/boundary) of its unit, or summarise it (DEM units: d, tau)."};
  app.footer(
      "Keys while playing on a terminal: space pause/resume, s step one frame, q quit. Over DDS: granctl replay "
      "pause|resume|step|seek T.\nExit codes: 0 done, 64 usage, 65 bad session file, 78 bad --dds-config.\n"
      "Example: deploy/netns-launch build/bin/granreplay play run.h5 --rate 2 --loop   (docs/granreplay.md)");
  granflow::granreplay::PlayOptions play_options;
  granflow::granreplay::InfoOptions info_options;
  granflow::granreplay::add_command_line(app, play_options, info_options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 64;
  }
  try {
    if (app.get_subcommand("play")->parsed()) return play(play_options);
    return info(info_options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granreplay: %s\n", e.what());
    return granflow::exit_code(e);
  }
}
