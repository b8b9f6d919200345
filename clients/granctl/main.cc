// granctl: the operator's command-line tool for a running granflowd (DDS).
//
// Examples (a daemon of unit "silo" on domain 0, this machine):
//   build/bin/granctl orifice close            # exit 0 when the daemon accepted it
//   build/bin/granctl push --speed 0.05        # plate up at 0.05 sqrt(g d)
//   build/bin/granctl --json state             # the applied boundary state, one JSON object
//   build/bin/granctl watch --field speed      # live heat map; Ctrl-C ends it
//   build/bin/granctl replay seek 12.5         # a running granreplay jumps to t = 12.5 tau
//
// Exit codes: 0 accepted (or printed), 1 rejected by the daemon or
// granreplay (reason printed), 69 no daemon (granreplay for `replay`) of the
// unit matched or answered within --timeout, 77 the DDS-Security permissions
// of --dds-config do not allow it (e.g. a viewer's command),
// 64 bad command line, 78 bad --dds-config, 70 anything else. docs/granctl.md.
#include <cstdio>
#include <exception>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "granctl/command_client.hh"
#include "granctl/command_line.hh"
#include "granctl/connection.hh"
#include "granctl/last_sample.hh"
#include "granctl/report.hh"
#include "granctl/watch_view.hh"
#include "model/errors.hh"

namespace {

using namespace granflow::granctl;

granflow::BoundaryCommand command_for(const GranctlOptions& o) {
  granflow::BoundaryCommand c;
  c.unit(o.unit);
  c.source(command_source());
  c.seq(fresh_seq());
  c.push_speed(0);
  c.orifice_width(0);
  switch (o.action) {
    case Action::orifice_open: c.kind(granflow::ORIFICE_OPEN); c.orifice_width(o.orifice_width); break;
    case Action::orifice_close: c.kind(granflow::ORIFICE_CLOSE); break;
    case Action::push: c.kind(granflow::SET_PUSH_SPEED); c.push_speed(o.push_speed); break;
    case Action::pause: c.kind(granflow::PAUSE); break;
    case Action::resume: c.kind(granflow::RESUME); break;
    case Action::reset: c.kind(granflow::RESET); break;
    default: throw std::logic_error("not a command: " + action_name(o.action));
  }
  return c;
}

granflow::ReplayCommand replay_command_for(const GranctlOptions& o) {
  granflow::ReplayCommand c;
  c.unit(o.unit);
  c.source(command_source());
  c.seq(fresh_seq());
  c.seek_time(0);
  switch (o.action) {
    case Action::replay_pause: c.kind(granflow::REPLAY_PAUSE); break;
    case Action::replay_resume: c.kind(granflow::REPLAY_RESUME); break;
    case Action::replay_step: c.kind(granflow::REPLAY_STEP); break;
    case Action::replay_seek: c.kind(granflow::REPLAY_SEEK); c.seek_time(o.seek_time); break;
    default: throw std::logic_error("not a replay command: " + action_name(o.action));
  }
  return c;
}

void print(const std::string& text) {
  std::fwrite(text.data(), 1, text.size(), stdout);
  std::fflush(stdout);
}

/// state / status: the daemon's last transient-local sample, printed.
template <class Sample>
int print_last(granflow::dds::Participant& participant, const GranctlOptions& o, granflow::dds::TopicKind kind,
               std::string (*text)(const Sample&), std::string (*json)(const Sample&)) {
  Sample sample;
  const SampleWait got = wait_for_last_sample(participant, o.unit, kind, Deadline(o.timeout), sample);
  if (got == SampleWait::received) {
    print(o.json ? json(sample) : text(sample));
    return 0;
  }
  const std::string topic = granflow::dds::topic_name(o.unit, kind);
  const std::string message =
      got == SampleWait::no_writer
          ? fmt::format("no daemon of unit '{}' on domain {} within {} s (no writer on {})", o.unit, o.domain,
                        o.timeout, topic)
          : fmt::format("the daemon of unit '{}' published nothing on {} within {} s", o.unit, topic, o.timeout);
  if (o.json) print(unavailable_json(o.unit, got == SampleWait::no_writer ? "no_daemon" : "no_answer", message));
  std::fprintf(stderr, "granctl: %s\n", message.c_str());
  return 69;
}

/// Prints the outcome of a command (JSON, or text: on stderr when unanswered); its exit code.
template <class Outcome>
int report_outcome(const GranctlOptions& o, const Outcome& outcome) {
  if (o.json) print(outcome_json(outcome));
  else if (exit_code(outcome) == 69) std::fputs(("granctl: " + outcome_text(outcome)).c_str(), stderr);
  else print(outcome_text(outcome));
  return exit_code(outcome);
}

int run(const GranctlOptions& o) {
  granflow::dds::route_dds_log_to_stderr();
  const auto participant = open_participant(o);
  if (is_command(o.action))
    return report_outcome(o, send_command(*participant, command_for(o), Deadline(o.timeout)));
  if (is_replay_command(o.action))
    return report_outcome(o, send_command(*participant, replay_command_for(o), Deadline(o.timeout)));
  switch (o.action) {
    case Action::state:
      return print_last<granflow::BoundaryState>(*participant, o, granflow::dds::TopicKind::state, state_text,
                                                 state_json);
    case Action::status:
      return print_last<granflow::Status>(*participant, o, granflow::dds::TopicKind::status, status_text,
                                          status_json);
    case Action::watch: return watch(*participant, o);
    default: return 70;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"granctl: send boundary commands to a running granflowd and read its state over DDS "
               "(DEM units: d, tau, sqrt(g d))."};
  app.footer(
      "Exit codes: 0 accepted/printed, 1 rejected (reason printed), 69 no daemon matched or answered within "
      "--timeout, 77 not permitted by the DDS-Security permissions, 64 usage, 78 bad --dds-config.\n"
      "Example: granctl --unit silo orifice open --width 6");
  GranctlOptions options;
  add_command_line(app, options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints help, or the error
    return rc == 0 ? 0 : 64;
  }
  try {
    finish_options(app, options);
    return run(options);
  } catch (const granflow::dds::PermissionDenied& e) {
    // A secured granctl whose permissions refuse the topic (a viewer's
    // command): said at once, not after --timeout (EX_NOPERM).
    if (options.json) print(unavailable_json(options.unit, "not_permitted", e.what()));
    std::fprintf(stderr, "granctl: %s\n", e.what());
    return 77;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "granctl: %s\n", e.what());
    return granflow::exit_code(e);
  }
}
