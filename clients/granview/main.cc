// granview: the browser dashboard of running granflowd units (DDS -> HTTP).
//
// Examples (daemons on domain 0, this machine):
//   build/bin/granview --units silo                 # http://127.0.0.1:8080/
//   build/bin/granview --all --read-only            # every unit found, no controls (control-room wall)
//   build/bin/granview --units a,b --listen 127.0.0.1:0 --max-fps 10
//
// The page (embedded in the binary) shows, per unit, heat maps of the x-z
// slice of phi, speed and pressure, the free surface, Status, BoundaryState,
// a time plot of discharge rate and real-time factor, and operator controls
// (absent with --read-only). Binds to loopback unless --listen names another
// address. Exit codes: 0 after SIGINT/SIGTERM, 64 bad command line, 74
// cannot listen, 78 bad --dds-config, 70 anything else. docs/granview.md.
#include <pthread.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <thread>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "granctl/connection.hh"
#include "granview/bridge.hh"
#include "granview/command_line.hh"
#include "granview/dashboard_server.hh"
#include "granview/event_board.hh"
#include "model/errors.hh"

namespace {

using namespace granflow::granview;

int run(const GranviewOptions& options) {
  // SIGINT/SIGTERM are taken by one thread (sigwait), never delivered to the others.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  signal(SIGPIPE, SIG_IGN);  // a browser that went away is a failed write, not a dead server

  granflow::dds::route_dds_log_to_stderr();
  EventBoard board;
  Bridge bridge(options, board);
  DashboardServer server(options, bridge, board);
  std::string error;
  if (!server.bind(error)) {
    std::fprintf(stderr, "granview: %s\n", error.c_str());
    return 74;
  }
  bridge.start();
  std::string units;
  for (const auto& unit : options.units) units += (units.empty() ? "" : ",") + unit;
  std::printf("granview: serving http://%s:%d/ (domain %d, units %s%s%s)\n", options.listen_host.c_str(), server.port(),
              options.domain, units.empty() ? "-" : units.c_str(), options.all ? " + discovered" : "",
              options.read_only ? ", read-only" : "");
  std::fflush(stdout);

  std::thread waiter([&] {
    int sig = 0;
    sigwait(&signals, &sig);
    spdlog::info("granview: signal {}, stopping", sig);
    board.close();
    server.stop();
  });
  server.serve();
  // serve() also returns if the listening socket fails: wake the waiter then.
  pthread_kill(waiter.native_handle(), SIGTERM);
  waiter.join();
  board.close();
  bridge.stop();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"granview: a live dashboard of running granflowd units in the browser (DDS -> HTTP, Server-Sent "
               "Events). DEM units: d, tau, sqrt(g d), m g/d^2."};
  app.footer(
      "Exit codes: 0 stopped by SIGINT/SIGTERM, 64 usage, 74 cannot listen, 78 bad --dds-config.\n"
      "Example: granview --domain 0 --units silo --listen 127.0.0.1:8080   (then open http://127.0.0.1:8080/)");
  GranviewOptions options;
  std::string listen = "127.0.0.1:8080";
  add_command_line(app, options, listen);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 64;
  }
  try {
    finish_options(options, listen);
    return run(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granview: %s\n", e.what());
    return granflow::exit_code(e);
  }
}
