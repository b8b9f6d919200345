// granreplay's command line (CLI11): `play` and `info`, with units (tau for
// sim times, m for the bead diameter, s for wall time).
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace granflow::granreplay {

/// Which of the replayed topics get samples (--topics).
struct ReplayTopics {
  bool fields = true, status = true, state = true;
};

struct PlayOptions {
  std::string session;                  ///< the session file (.h5)
  std::string unit;                     ///< "" = the file's unit (v2), else "silo" (granflowd's default)
  int domain = 0;                       ///< DDS domain id, 0..232
  double rate = 1;                      ///< replay speed: 2 = twice as fast as recorded
  bool loop = false;                    ///< start again after the last frame
  double start_offset = 0;              ///< tau after the first frame: where to start
  std::optional<double> end;            ///< tau after the first frame: where to stop
  bool start_paused = false;            ///< wait for resume (or step) before the first frame
  bool hold = false;                    ///< at the end, stay paused (seek / step still work) instead of exiting
  bool wait_for_reader = false;         ///< start the clock when a reader of the fields topic is matched
  std::string topics = "fields,status,state";
  ReplayTopics topic_set;               ///< parsed --topics
  std::string dds_config;               ///< TOML file with a [dds] table (docs/dds.md); "" = loopback only
  std::optional<double> bead_diameter;  ///< m: tau -> seconds for files without wall times (default: the file's, else 1 mm)
  bool keys = true;                     ///< terminal keys when stdin is a terminal
  bool quiet = false;                   ///< no progress line
};

struct InfoOptions {
  std::string session;
  std::optional<double> bead_diameter;  ///< m, as for play
};

/// Adds the `play` and `info` subcommands to `app`, bound to the options.
void add_command_line(CLI::App& app, PlayOptions& play, InfoOptions& info);

/// Checks what CLI11 cannot (rate, offsets, topics, unit, domain). Throws UsageError.
void finish_play_options(PlayOptions& o);

/// Parses "fields,status,state" (any non-empty subset). Throws UsageError.
ReplayTopics parse_topics(const std::string& list);

}  // namespace granflow::granreplay
