// send_command: the operator's half of the command protocol (DESIGN.md §4).
// Subscribes to the unit's acks first, waits until a daemon is matched on
// both topics (its command reader matches our writer, its ack writer our
// reader), sends one BoundaryCommand and waits for the CommandAck that
// carries this command's source and seq, ignoring everyone else's.
#pragma once

#include <cstdint>
#include <string>

#include "dds/participant.hh"
#include "granctl/connection.hh"
#include "granflow.h"

namespace granflow::granctl {

/// What became of one command.
struct CommandOutcome {
  enum class Result {
    accepted,   ///< the daemon applied it (exit 0)
    rejected,   ///< the daemon refused it, ack.reason() says why (exit 1)
    no_daemon,  ///< no daemon of the unit matched before the deadline (exit 69)
    no_answer,  ///< matched and sent, but no ack before the deadline (exit 69)
  };
  Result result = Result::no_daemon;
  granflow::BoundaryCommand command;  ///< what was (or would have been) sent
  granflow::CommandAck ack;           ///< the daemon's answer (accepted / rejected)
  double match_seconds = 0;           ///< s from start until the daemon was matched
  double round_trip_seconds = 0;      ///< s from write to the ack's arrival
  std::string detail;                 ///< no_daemon / no_answer: what was missing
};

/// Sends `command` (unit, source and seq filled in) to its unit's daemon on
/// `participant`, waiting at most until `deadline`.
CommandOutcome send_command(dds::Participant& participant, const granflow::BoundaryCommand& command,
                            const Deadline& deadline);

/// A fresh seq for this process's source: microseconds since the Unix epoch,
/// so that a later process that reuses a pid (hence the same source) still
/// sends a seq the daemon has not seen from that source, with no state file.
std::uint64_t fresh_seq();

}  // namespace granflow::granctl
