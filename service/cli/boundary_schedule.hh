// BoundarySchedule: a scripted sequence of boundary commands for `granflow
// run --schedule FILE` (docs/cli.md), so a batch run can replay what an
// operator would do to a daemon: open or close the orifice, change its width,
// set the plate's push speed, each at a given sim time. The file is TOML:
//
//   [[command]]
//   t = 0.5              # sim time, tau (>= 0)
//   orifice = "open"     # or "closed" (optional)
//   orifice_width = 4.0  # d, > 0 (optional)
//   push_speed = 0.05    # d / tau, + up (optional)
//
// The run lands a step on each command's time (as it does on frame times) and
// applies the command there, after the step that reaches it; commands at the
// same time apply in file order.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace granflow {

class RunModel;

/// One timed command: what it sets (unset members are left as they are).
struct ScheduledCommand {
  double time = 0;                     ///< tau
  std::optional<bool> orifice_open;
  std::optional<double> orifice_width; ///< d
  std::optional<double> push_speed;    ///< d / tau
  std::string text;                    ///< for logs, e.g. "orifice open, width 4 d"
};

class BoundarySchedule {
 public:
  BoundarySchedule() = default;
  /// Reads `path`. Throws ConfigError naming the file, line and key.
  static BoundarySchedule read(const std::string& path);

  const std::vector<ScheduledCommand>& commands() const { return commands_; }
  /// Time of the next command not yet applied; infinity when none is left.
  double next_time() const {
    return next_ < commands_.size() ? commands_[next_].time : std::numeric_limits<double>::infinity();
  }
  /// A run restored at time t: the commands before it were applied before
  /// the checkpoint (their effect is in its boundary state) and are skipped;
  /// one at t itself (within rounding) was not yet: the run applies it after
  /// the step that reached t, and a checkpoint of that step is written first.
  void skip_before(double t);
  /// Applies every command due at time t (within rounding), logging each.
  void apply_due(double t, RunModel& model);

 private:
  std::vector<ScheduledCommand> commands_;  ///< sorted by time (stable)
  size_t next_ = 0;
};

}  // namespace granflow
