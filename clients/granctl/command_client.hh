// send_command: the operator's half of the command protocol (DESIGN.md §4),
// for the daemon's boundary commands (cmd/boundary -> ack/boundary) and
// granreplay's replay commands (cmd/replay -> ack/replay). Subscribes to the
// unit's acks first, waits until a responder is matched on both topics (its
// command reader matches our writer, its ack writer our reader), sends one
// command and waits for the ack that carries this command's source and seq,
// ignoring everyone else's.
#pragma once

#include <cstdint>
#include <string>

#include "dds/participant.hh"
#include "granctl/connection.hh"
#include "granflow.h"

namespace granflow::granctl {

/// What became of one command.
enum class CommandResult {
  accepted,   ///< the responder applied it (exit 0)
  rejected,   ///< the responder refused it, ack.reason() says why (exit 1)
  no_daemon,  ///< no responder of the unit matched before the deadline (exit 69)
  no_answer,  ///< matched and sent, but no ack before the deadline (exit 69)
};

template <class Command, class Ack>
struct Outcome {
  using Result = CommandResult;
  Result result = Result::no_daemon;
  Command command;                  ///< what was (or would have been) sent
  Ack ack;                          ///< the answer (accepted / rejected)
  double match_seconds = 0;         ///< s from start until the responder was matched
  double round_trip_seconds = 0;    ///< s from write to the ack's arrival
  std::string detail;               ///< no_daemon / no_answer: what was missing
};

/// A BoundaryCommand to granflowd and its CommandAck.
using CommandOutcome = Outcome<granflow::BoundaryCommand, granflow::CommandAck>;
/// A ReplayCommand to granreplay and its ReplayAck.
using ReplayOutcome = Outcome<granflow::ReplayCommand, granflow::ReplayAck>;

/// Sends `command` (unit, source and seq filled in) to its unit's daemon on
/// `participant`, waiting at most until `deadline`.
CommandOutcome send_command(dds::Participant& participant, const granflow::BoundaryCommand& command,
                            const Deadline& deadline);
/// Sends `command` to its unit's granreplay, as above.
ReplayOutcome send_command(dds::Participant& participant, const granflow::ReplayCommand& command,
                           const Deadline& deadline);

/// A fresh seq for this process's source: microseconds since the Unix epoch,
/// so that a later process that reuses a pid (hence the same source) still
/// sends a seq the daemon has not seen from that source, with no state file.
std::uint64_t fresh_seq();

}  // namespace granflow::granctl
