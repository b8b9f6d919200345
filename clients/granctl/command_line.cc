#include "granctl/command_line.hh"

#include <fmt/format.h>

#include <cmath>
#include <map>

#include "dds/topic_names.hh"
#include "model/errors.hh"

namespace granflow::granctl {

std::string action_name(Action a) {
  switch (a) {
    case Action::orifice_open: return "orifice open";
    case Action::orifice_close: return "orifice close";
    case Action::push: return "push";
    case Action::pause: return "pause";
    case Action::resume: return "resume";
    case Action::reset: return "reset";
    case Action::state: return "state";
    case Action::status: return "status";
    case Action::watch: return "watch";
    case Action::replay_pause: return "replay pause";
    case Action::replay_resume: return "replay resume";
    case Action::replay_step: return "replay step";
    case Action::replay_seek: return "replay seek";
  }
  return "";
}

std::string field_name(WatchField f) {
  switch (f) {
    case WatchField::phi: return "phi";
    case WatchField::speed: return "speed";
    case WatchField::pressure: return "pressure";
  }
  return "";
}

void add_command_line(CLI::App& app, GranctlOptions& o) {
  app.require_subcommand(1);
  app.add_option("--unit", o.unit, "the daemon's unit (silo name): topics rt/granflow/UNIT/...")
      ->capture_default_str();
  app.add_option("--domain", o.domain, "DDS domain id (0..232)")->capture_default_str();
  app.add_option("--timeout", o.timeout, "seconds to wait for a daemon and its answer (> 0)")
      ->capture_default_str();
  app.add_flag("--json", o.json, "print the result as one JSON object (watch: one JSON line per frame)");
  app.add_option("--dds-config", o.dds_config,
                 "TOML file with a [dds] table naming the network (docs/dds.md); default: this machine only")
      ->check(CLI::ExistingFile);

  CLI::App* orifice = app.add_subcommand("orifice", "open or close the orifice");
  orifice->require_subcommand(1);
  CLI::App* open = orifice->add_subcommand("open", "open the orifice");
  open->add_option("--width", o.orifice_width, "slot width, d (0 = keep the current width)")->capture_default_str();
  orifice->add_subcommand("close", "close the orifice");

  CLI::App* push = app.add_subcommand("push", "move the pushed base section (plate) at a speed");
  push->add_option("--speed", o.push_speed, "plate speed, sqrt(g d); + is up, 0 stops it")->required();

  app.add_subcommand("pause", "stop stepping the model (topics stay served)");
  app.add_subcommand("resume", "continue after pause");
  app.add_subcommand("reset", "restart the scene from its initial packing (also clears a failure)");
  app.add_subcommand("state", "print the daemon's last BoundaryState");
  app.add_subcommand("status", "print the daemon's last Status");

  CLI::App* replay = app.add_subcommand("replay", "control a running granreplay of the unit (docs/granreplay.md)");
  replay->require_subcommand(1);
  replay->add_subcommand("pause", "stop publishing new samples");
  replay->add_subcommand("resume", "continue at the recorded timing");
  replay->add_subcommand("step", "publish exactly the next frame, then stay paused");
  CLI::App* seek = replay->add_subcommand("seek", "jump to the first frame at or after a sim time (pause state kept)");
  seek->add_option("time", o.seek_time, "sim time, tau")->required();

  CLI::App* watch = app.add_subcommand("watch", "live heat map of the x-z slice (y-averaged) with a status line");
  const std::map<std::string, WatchField> fields{
      {"phi", WatchField::phi}, {"speed", WatchField::speed}, {"pressure", WatchField::pressure}};
  watch->add_option("--field", o.field, "phi, speed (|velocity|) or pressure (-tr(stress)/3)")
      ->transform(CLI::CheckedTransformer(fields))
      ->default_str("phi");
  watch->add_option("--frames", o.frames, "print this many frames and exit (default on a non-terminal: 1)");
  const std::map<std::string, Colors> colors{{"auto", Colors::automatic},
                                             {"256", Colors::ansi256},
                                             {"truecolor", Colors::truecolor},
                                             {"plain", Colors::plain}};
  watch->add_option("--colors", o.colors, "auto (truecolor if COLORTERM says so, else 256), 256, truecolor, plain")
      ->transform(CLI::CheckedTransformer(colors))
      ->default_str("auto");
}

void finish_options(const CLI::App& app, GranctlOptions& o) {
  if (const CLI::App* orifice = app.get_subcommand("orifice"); orifice->parsed())
    o.action = orifice->get_subcommand("open")->parsed() ? Action::orifice_open : Action::orifice_close;
  else if (app.get_subcommand("push")->parsed())
    o.action = Action::push;
  else if (app.get_subcommand("pause")->parsed())
    o.action = Action::pause;
  else if (app.get_subcommand("resume")->parsed())
    o.action = Action::resume;
  else if (app.get_subcommand("reset")->parsed())
    o.action = Action::reset;
  else if (app.get_subcommand("state")->parsed())
    o.action = Action::state;
  else if (app.get_subcommand("status")->parsed())
    o.action = Action::status;
  else if (app.get_subcommand("watch")->parsed())
    o.action = Action::watch;
  else if (const CLI::App* replay = app.get_subcommand("replay"); replay->parsed())
    o.action = replay->get_subcommand("pause")->parsed()    ? Action::replay_pause
               : replay->get_subcommand("resume")->parsed() ? Action::replay_resume
               : replay->get_subcommand("step")->parsed()   ? Action::replay_step
                                                            : Action::replay_seek;
  else
    throw UsageError("no command given (run granctl --help)");

  try {
    dds::validate_unit_name(o.unit);
    dds::validate_domain_id(o.domain);
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  }
  if (!(std::isfinite(o.timeout) && o.timeout > 0 && o.timeout <= 86400))
    throw UsageError(fmt::format("--timeout {}: must be a number of seconds in (0, 86400]", o.timeout));
  if (o.action == Action::replay_seek && !std::isfinite(o.seek_time))
    throw UsageError(fmt::format("replay seek {}: must be a finite sim time in tau", o.seek_time));
  if (o.frames && *o.frames < 1) throw UsageError(fmt::format("--frames {}: must be at least 1", *o.frames));
  // Speeds and widths are checked by the daemon, which alone knows the scene
  // (plate range, container width): granctl sends any number it could parse.
}

}  // namespace granflow::granctl
