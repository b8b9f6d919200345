// Validation of a BoundaryCommand before it touches the model (DESIGN.md §4):
// a rejected command changes nothing; the reason goes into its CommandAck and
// into BoundaryState.last_rejected_reason.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "granflow.h"

namespace granflow::dds {

/// Fastest plate speed a command may ask for, sqrt(g d) (the pushed-base
/// experiments use <= 0.1; the model's plate steps stay far below a cell).
inline constexpr double kMaxPushSpeed = 1.0;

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

/// The seqs each source has used: a seq at or below the highest one seen
/// from a source (accepted or rejected) is a duplicate.
class SeqHistory {
 public:
  /// 0 if nothing was seen from `source`.
  uint64_t last(const std::string& source) const;
  void record(const std::string& source, uint64_t seq);
  void clear() { last_.clear(); }

 private:
  std::map<std::string, uint64_t> last_;
};

/// Why `command` must be rejected; "" if it is valid. Does not record its seq.
std::string command_rejection(const granflow::BoundaryCommand& command, const CommandContext& context,
                              const SeqHistory& history);

/// "orifice_open", "set_push_speed", ...; "unknown(99)" for a value outside the enum.
std::string kind_name(granflow::CommandKind kind);

}  // namespace granflow::dds
