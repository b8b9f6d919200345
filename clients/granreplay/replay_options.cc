#include "granreplay/replay_options.hh"

#include <cmath>
#include <sstream>

#include <fmt/format.h>

#include "dds/topic_names.hh"
#include "model/errors.hh"

namespace granflow::granreplay {

void add_command_line(CLI::App& app, PlayOptions& p, InfoOptions& i) {
  app.require_subcommand(1);

  CLI::App* play = app.add_subcommand(
      "play", "republish a recorded session onto the unit's topics (fields, status, state/boundary) at the "
              "recorded timing scaled by --rate; keys (space, s, q) and rt/granflow/UNIT/cmd/replay control it");
  play->add_option("session", p.session, "the session file (.h5)")->required();
  play->add_option("--unit", p.unit, "unit to publish as (default: the file's unit; 'silo' for a granflow run file)");
  play->add_option("--domain", p.domain, "DDS domain id (0..232)")->capture_default_str();
  play->add_option("--rate", p.rate, "replay speed: 2 = twice as fast as recorded, 0.5 = half")->capture_default_str();
  play->add_flag("--loop", p.loop, "start again after the last frame");
  play->add_option("--start-offset", p.start_offset, "start this many tau (sim time) after the first frame")
      ->capture_default_str();
  play->add_option("--end", p.end, "stop after the frame this many tau (sim time) after the first frame");
  play->add_flag("--start-paused", p.start_paused, "wait for resume (space, or granctl replay resume) or a step");
  play->add_flag("--hold", p.hold, "at the end stay paused and serving (seek and step still work) instead of exiting");
  play->add_flag("--wait-for-reader", p.wait_for_reader,
                 "start the clock once a reader of the fields topic is matched (scripted runs)");
  play->add_option("--topics", p.topics, "comma-separated subset of fields,status,state to publish")
      ->capture_default_str();
  play->add_option("--dds-config", p.dds_config,
                   "TOML file with a [dds] table naming the network (docs/dds.md); default: this machine only")
      ->check(CLI::ExistingFile);
  play->add_option("--bead-diameter", p.bead_diameter,
                   "bead diameter, m: times a recording without wall times (granflow run) by sim time x "
                   "sqrt(D / 9.81) s per tau (default: the file's bead_diameter, else 0.001)");
  play->add_flag("!--no-keys", p.keys, "ignore the terminal's keys even when stdin is a terminal");
  play->add_flag("--quiet,-q", p.quiet, "no progress line");

  CLI::App* info = app.add_subcommand(
      "info", "print a session's scene, duration, frames, the commands it recorded and a summary of its status");
  info->add_option("session", i.session, "the session file (.h5)")->required();
  info->add_option("--bead-diameter", i.bead_diameter,
                   "bead diameter, m, for the wall-clock duration of a recording without wall times");
}

ReplayTopics parse_topics(const std::string& list) {
  ReplayTopics t{false, false, false};
  std::istringstream in(list);
  bool any = false;
  for (std::string name; std::getline(in, name, ',');) {
    if (name == "fields") t.fields = true;
    else if (name == "status") t.status = true;
    else if (name == "state") t.state = true;
    else throw UsageError(fmt::format("--topics {}: '{}' is not one of fields, status, state", list, name));
    any = true;
  }
  if (!any) throw UsageError("--topics: name at least one of fields, status, state");
  return t;
}

void finish_play_options(PlayOptions& o) {
  if (!(std::isfinite(o.rate) && o.rate > 0 && o.rate <= 1e6))
    throw UsageError(fmt::format("--rate {}: must be a number in (0, 1e6]", o.rate));
  if (!(std::isfinite(o.start_offset) && o.start_offset >= 0))
    throw UsageError(fmt::format("--start-offset {}: must be a number of tau >= 0", o.start_offset));
  if (o.end && !(std::isfinite(*o.end) && *o.end >= o.start_offset))
    throw UsageError(fmt::format("--end {}: must be a number of tau >= --start-offset ({})", *o.end, o.start_offset));
  if (o.bead_diameter && !(std::isfinite(*o.bead_diameter) && *o.bead_diameter > 0))
    throw UsageError(fmt::format("--bead-diameter {}: must be a positive number of metres", *o.bead_diameter));
  if (o.loop && o.hold) throw UsageError("--loop and --hold: a looping replay has no end to hold");
  o.topic_set = parse_topics(o.topics);
  try {
    if (!o.unit.empty()) dds::validate_unit_name(o.unit);
    dds::validate_domain_id(o.domain);
  } catch (const ConfigError& e) {
    throw UsageError(e.what());
  }
}

}  // namespace granflow::granreplay
