#include "granctl/report.hh"

#include <fmt/format.h>

#include <cmath>

#include "dds/command_validation.hh"
#include "granctl/json_object.hh"

namespace granflow::granctl {

int exit_code(CommandResult result) {
  switch (result) {
    case CommandOutcome::Result::accepted: return 0;
    case CommandOutcome::Result::rejected: return 1;
    case CommandOutcome::Result::no_daemon:
    case CommandOutcome::Result::no_answer: return 69;
  }
  return 70;
}

std::string result_name(CommandResult result) {
  switch (result) {
    case CommandOutcome::Result::accepted: return "accepted";
    case CommandOutcome::Result::rejected: return "rejected";
    case CommandOutcome::Result::no_daemon: return "no_daemon";
    case CommandOutcome::Result::no_answer: return "no_answer";
  }
  return "";
}

namespace {

std::string yes_no(bool b) { return b ? "yes" : "no"; }

/// Seconds as milliseconds rounded to microseconds.
double milliseconds(double seconds) { return std::round(seconds * 1e6) / 1e3; }

}  // namespace

std::string describe(const granflow::BoundaryCommand& c) {
  switch (c.kind()) {
    case granflow::ORIFICE_OPEN:
      return c.orifice_width() == 0 ? "orifice open" : fmt::format("orifice open --width {}", c.orifice_width());
    case granflow::ORIFICE_CLOSE: return "orifice close";
    case granflow::SET_PUSH_SPEED: return fmt::format("push --speed {}", c.push_speed());
    case granflow::PAUSE: return "pause";
    case granflow::RESUME: return "resume";
    case granflow::RESET: return "reset";
  }
  return dds::kind_name(c.kind());
}

std::string describe(const granflow::ReplayCommand& c) {
  switch (c.kind()) {
    case granflow::REPLAY_PAUSE: return "replay pause";
    case granflow::REPLAY_RESUME: return "replay resume";
    case granflow::REPLAY_STEP: return "replay step";
    case granflow::REPLAY_SEEK: return fmt::format("replay seek {}", c.seek_time());
  }
  return fmt::format("replay unknown({})", static_cast<int>(c.kind()));
}

namespace {

std::string kind_of(const granflow::BoundaryCommand& c) { return dds::kind_name(c.kind()); }
std::string kind_of(const granflow::ReplayCommand& c) {
  switch (c.kind()) {
    case granflow::REPLAY_PAUSE: return "replay_pause";
    case granflow::REPLAY_RESUME: return "replay_resume";
    case granflow::REPLAY_STEP: return "replay_step";
    case granflow::REPLAY_SEEK: return "replay_seek";
  }
  return fmt::format("unknown({})", static_cast<int>(c.kind()));
}

/// The members only one kind of command has.
void add_arguments(JsonObject& j, const granflow::BoundaryCommand& c) {
  if (c.kind() == granflow::SET_PUSH_SPEED) j.add("push_speed", c.push_speed());
  if (c.kind() == granflow::ORIFICE_OPEN) j.add("orifice_width", c.orifice_width());
}
void add_arguments(JsonObject& j, const granflow::ReplayCommand& c) {
  if (c.kind() == granflow::REPLAY_SEEK) j.add("seek_time", c.seek_time());
}

template <class Command, class Ack>
std::string text_of(const Outcome<Command, Ack>& o) {
  const std::string what = fmt::format("{} (unit {}, {} seq {})", describe(o.command), o.command.unit(),
                                       o.command.source(), o.command.seq());
  switch (o.result) {
    case CommandResult::accepted:
      return fmt::format("accepted: {}, applied at t = {:.6g} tau\n", what, o.ack.sim_time_applied());
    case CommandResult::rejected:
      return fmt::format("rejected: {}: {}\n", what, o.ack.reason());
    case CommandResult::no_daemon:
    case CommandResult::no_answer:
      return fmt::format("no answer: {}: {}\n", what, o.detail);
  }
  return "";
}

template <class Command, class Ack>
std::string json_of(const Outcome<Command, Ack>& o) {
  JsonObject j;
  j.add("result", result_name(o.result))
      .add("command", describe(o.command))
      .add("kind", kind_of(o.command))
      .add("unit", o.command.unit())
      .add("source", o.command.source())
      .add("seq", static_cast<std::uint64_t>(o.command.seq()));
  add_arguments(j, o.command);
  const bool answered = o.result == CommandResult::accepted || o.result == CommandResult::rejected;
  j.add("accepted", o.result == CommandResult::accepted);
  if (answered) {
    j.add("reason", o.ack.reason())
        .add("sim_time_applied", o.ack.sim_time_applied())
        .add("round_trip_ms", milliseconds(o.round_trip_seconds));
  } else {
    j.add("reason", o.detail).add_null("sim_time_applied").add_null("round_trip_ms");
  }
  j.add("match_ms", milliseconds(o.match_seconds));
  return j.str() + "\n";
}

}  // namespace

std::string outcome_text(const CommandOutcome& o) { return text_of(o); }
std::string outcome_json(const CommandOutcome& o) { return json_of(o); }
std::string outcome_text(const ReplayOutcome& o) { return text_of(o); }
std::string outcome_json(const ReplayOutcome& o) { return json_of(o); }

std::string state_text(const granflow::BoundaryState& s) {
  std::string out;
  const auto line = [&](const char* key, const std::string& value) { out += fmt::format("{:<15}{}\n", key, value); };
  line("unit", s.unit());
  line("sim time", fmt::format("{:.6g} tau", s.sim_time()));
  line("orifice", fmt::format("{}, width {:.6g} d", s.orifice_open() ? "open" : "closed", s.orifice_width()));
  line("push speed", fmt::format("{:.6g} sqrt(g d)", s.push_speed()));
  line("plate", s.has_plate() ? fmt::format("height {:.6g} d", s.plate_height()) : "none (scene has no pushed section)");
  line("paused", yes_no(s.paused()));
  line("last accepted", s.last_accepted_seq() == 0 ? "none"
                                                   : fmt::format("{} seq {}", s.last_accepted_source(),
                                                                 s.last_accepted_seq()));
  line("last rejected", s.last_rejected_seq() == 0
                            ? "none"
                            : fmt::format("{} seq {}: {}", s.last_rejected_source(), s.last_rejected_seq(),
                                          s.last_rejected_reason()));
  return out;
}

std::string state_json(const granflow::BoundaryState& s) {
  JsonObject j;
  j.add("unit", s.unit())
      .add("sim_time", s.sim_time())
      .add("orifice_open", s.orifice_open())
      .add("orifice_width", s.orifice_width())
      .add("push_speed", s.push_speed())
      .add("plate_height", s.plate_height())
      .add("has_plate", s.has_plate())
      .add("paused", s.paused())
      .add("last_accepted_source", s.last_accepted_source())
      .add("last_accepted_seq", static_cast<std::uint64_t>(s.last_accepted_seq()))
      .add("last_rejected_source", s.last_rejected_source())
      .add("last_rejected_seq", static_cast<std::uint64_t>(s.last_rejected_seq()))
      .add("last_rejected_reason", s.last_rejected_reason());
  return j.str() + "\n";
}

std::string status_text(const granflow::Status& s) {
  std::string out;
  const auto line = [&](const char* key, const std::string& value) { out += fmt::format("{:<17}{}\n", key, value); };
  line("unit", s.unit());
  line("health", s.health_message().empty() ? s.health() : fmt::format("{}: {}", s.health(), s.health_message()));
  line("sim time", fmt::format("{:.6g} tau", s.sim_time()));
  line("wall time", fmt::format("{:.6g} s", s.wall_time()));
  line("real-time factor", fmt::format("{:.3g} (requested {})", s.real_time_factor(),
                                       s.requested_pace() == 0 ? std::string("max") : fmt::format("{:.3g}", s.requested_pace())));
  line("tau per second", fmt::format("{:.4g}", s.tau_per_wall_second()));
  line("steps", fmt::format("{} continuum, {} discrete", s.continuum_steps(), s.discrete_steps()));
  line("particles", fmt::format("{} in, {} discharged ({:.4g} per tau)", s.particles(), s.discharged(),
                                s.discharge_rate()));
  line("clamps", fmt::format("{:.3g} d^3 solid (phi bounds), {} particle advections stopped at a wall",
                             s.solid_clamped(), s.particles_pushed_inside()));
  for (const auto& phase : s.phases()) line(("  " + phase.name()).c_str(), fmt::format("{:.4g} s", phase.seconds()));
  return out;
}

std::string status_json(const granflow::Status& s) {
  JsonObject phases;
  for (const auto& phase : s.phases()) phases.add(phase.name(), phase.seconds());
  JsonObject j;
  j.add("unit", s.unit())
      .add("sim_time", s.sim_time())
      .add("wall_time", s.wall_time())
      .add("real_time_factor", s.real_time_factor())
      .add("tau_per_wall_second", s.tau_per_wall_second())
      .add("requested_pace", s.requested_pace())
      .add("continuum_steps", static_cast<std::uint64_t>(s.continuum_steps()))
      .add("discrete_steps", static_cast<std::uint64_t>(s.discrete_steps()))
      .add("particles", static_cast<std::uint64_t>(s.particles()))
      .add("discharged", static_cast<std::uint64_t>(s.discharged()))
      .add("discharge_rate", s.discharge_rate())
      .add("solid_clamped", s.solid_clamped())
      .add("particles_pushed_inside", static_cast<std::uint64_t>(s.particles_pushed_inside()))
      .add("health", s.health())
      .add("health_message", s.health_message())
      .add_raw("phases", phases.str());
  return j.str() + "\n";
}

std::string unavailable_json(const std::string& unit, const std::string& result, const std::string& message) {
  return JsonObject().add("result", result).add("unit", unit).add("error", message).str() + "\n";
}

}  // namespace granflow::granctl
