// Validation of a BoundaryCommand before it touches the model (DESIGN.md §4):
// a rejected command changes nothing; the reason goes into its CommandAck and
// into BoundaryState.last_rejected_reason.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "dds/seq_history.hh"
#include "granflow.h"

namespace granflow::dds {

/// Fastest plate speed a command may ask for, sqrt(g d) (the pushed-base
/// experiments use <= 0.1; the model's plate steps stay far below a cell).
inline constexpr double kMaxPushSpeed = 1.0;
/// Longest source a command may name, bytes ("granctl@" + a 253-byte host name + ":pid" fits).
inline constexpr std::size_t kMaxSourceBytes = 272;

/// What a command is checked against: the daemon's unit and the model's
/// boundaries now.
struct CommandContext {
  std::string unit;             ///< the daemon's unit
  bool has_plate = false;       ///< the scene has a pushed base section
  double plate_height = 0;      ///< d, top of the plate now
  double plate_z_max = 0;       ///< d, highest plate position (push.z_max)
  double container_width = 0;   ///< d
  double orifice_center = 0;    ///< d
  bool failed = false;          ///< the model failed numerically: only reset, pause, resume
};

/// Why `source` cannot name a command's sender: empty, longer than
/// kMaxSourceBytes, not UTF-8, or with control characters; "" if it can.
/// A command's seq is recorded only when its source passes (and its unit is this daemon's).
std::string source_rejection(const std::string& source);

/// `text` as it may go into a log line, a reason or a JSON string: bytes
/// that are not printable UTF-8 as \xNN, cut after `max_bytes` with the
/// length said. A valid source or unit comes back unchanged.
std::string printable(const std::string& text, std::size_t max_bytes = kMaxSourceBytes);

/// The fate of a command: the rule it breaks (a short name for counting:
/// unit, source, seq, kind, model_failed, orifice_width, push_speed) and
/// why; both empty when it is valid.
struct Verdict {
  std::string rule;
  std::string reason;
  bool accepted() const { return reason.empty(); }
};
/// Judges `command` against the rules of docs/daemon.md, "Commands". Does not record its seq.
Verdict judge_command(const granflow::BoundaryCommand& command, const CommandContext& context,
                      const SeqHistory& history);

/// Why `command` must be rejected; "" if it is valid (judge_command's reason).
std::string command_rejection(const granflow::BoundaryCommand& command, const CommandContext& context,
                              const SeqHistory& history);

/// "orifice_open", "set_push_speed", ...; "unknown(99)" for a value outside the enum.
std::string kind_name(granflow::CommandKind kind);

}  // namespace granflow::dds
