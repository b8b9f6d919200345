// GranctlOptions: one granctl invocation as parsed from its command line:
// where to find the daemon (unit, domain, transports), how long to wait,
// how to print, and the command with its arguments (DEM units: d, sqrt(g d)).
#pragma once

#include <optional>
#include <string>

namespace granflow::granctl {

/// What granctl was asked to do.
enum class Action {
  orifice_open,   ///< BoundaryCommand ORIFICE_OPEN (width: orifice_width)
  orifice_close,  ///< BoundaryCommand ORIFICE_CLOSE
  push,           ///< BoundaryCommand SET_PUSH_SPEED (push_speed)
  pause,          ///< BoundaryCommand PAUSE
  resume,         ///< BoundaryCommand RESUME
  reset,          ///< BoundaryCommand RESET
  state,          ///< print the last BoundaryState (transient-local)
  status,         ///< print the last Status (transient-local)
  watch,          ///< live heat map of the FieldFrames
  replay_pause,   ///< ReplayCommand REPLAY_PAUSE to granreplay
  replay_resume,  ///< ReplayCommand REPLAY_RESUME
  replay_step,    ///< ReplayCommand REPLAY_STEP: exactly one frame
  replay_seek,    ///< ReplayCommand REPLAY_SEEK to seek_time
};

/// The quantity `watch` draws, per x-z cell averaged over y.
enum class WatchField {
  phi,       ///< packing fraction
  speed,     ///< |velocity|, sqrt(g d)
  pressure,  ///< -tr(stress)/3, m g/d^2 (compression positive)
};

/// How `watch` colours its cells.
enum class Colors {
  automatic,  ///< truecolor when COLORTERM says the terminal has it, else 256
  ansi256,    ///< ANSI 256-colour palette
  truecolor,  ///< 24-bit colour
  plain,      ///< no escape codes: an ASCII ramp
};

struct GranctlOptions {
  std::string unit = "silo";  ///< the daemon's unit (topic rt/granflow/<unit>/...)
  int domain = 0;             ///< DDS domain id, 0..232
  double timeout = 5;         ///< s: longest wait for a daemon and its answer
  bool json = false;          ///< print one JSON object (watch: one per frame)
  std::string dds_config;     ///< TOML file with a [dds] table (docs/dds.md); "" = loopback defaults

  Action action = Action::state;
  double orifice_width = 0;  ///< d; 0 = keep the daemon's current width
  double push_speed = 0;     ///< sqrt(g d), + is up
  double seek_time = 0;      ///< replay seek: sim time, tau

  WatchField field = WatchField::phi;
  std::optional<int> frames;  ///< watch: print this many frames and exit
  Colors colors = Colors::automatic;
};

/// True for the actions that send a ReplayCommand (to granreplay).
inline bool is_replay_command(Action a) {
  return a == Action::replay_pause || a == Action::replay_resume || a == Action::replay_step ||
         a == Action::replay_seek;
}

/// True for the actions that send a BoundaryCommand (to granflowd).
inline bool is_command(Action a) {
  return a != Action::state && a != Action::status && a != Action::watch && !is_replay_command(a);
}

/// The command's name as an operator types it, e.g. "orifice open", "push".
std::string action_name(Action a);

/// "phi", "speed" or "pressure".
std::string field_name(WatchField f);

}  // namespace granflow::granctl
