// CommandChannel: granview's persistent half of one unit's command protocol
// (DESIGN.md §4): a CommandAck reader and a BoundaryCommand writer made once
// when the unit is added (the ack reader first, as granctl does), so that by
// the time an operator clicks, the daemon has long matched both. send()
// waits until a daemon is matched on both topics, writes one command with
// this process's source and a fresh seq, and waits for the ack carrying that
// source and seq, ignoring every other. Commands of one unit go one at a
// time (browsers may click at once); acks are volatile, so a stale ack of an
// earlier command that timed out is skipped by its seq.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>

#include "dds/participant.hh"
#include "granflow.h"

namespace granflow::granview {

/// What became of one command sent from the page.
struct CommandResult {
  enum class Outcome {
    accepted,   ///< the daemon applied it
    rejected,   ///< the daemon refused it: ack.reason()
    no_daemon,  ///< no daemon of the unit matched within the timeout
    no_answer,  ///< matched and sent, no ack within the timeout
  };
  Outcome outcome = Outcome::no_daemon;
  granflow::BoundaryCommand command;  ///< as sent (unit, source, seq filled in)
  granflow::CommandAck ack;           ///< accepted / rejected: the daemon's answer
  double round_trip_seconds = 0;      ///< s from write to ack
  std::string detail;                 ///< no_daemon / no_answer: what was missing
};

/// "accepted", "rejected", "no_daemon", "no_answer".
const char* outcome_name(CommandResult::Outcome outcome);

/// "granview@<host>:<pid>": the source of this process's commands.
std::string granview_source();

class CommandChannel {
 public:
  /// Creates the unit's ack reader, then its command writer, on `participant`.
  CommandChannel(dds::Participant& participant, std::string unit);
  ~CommandChannel();
  CommandChannel(const CommandChannel&) = delete;
  CommandChannel& operator=(const CommandChannel&) = delete;

  /// Sends `command` (its kind and numbers; unit, source and seq are filled
  /// in here) and waits at most `timeout_seconds` in all.
  CommandResult send(granflow::BoundaryCommand command, double timeout_seconds);

 private:
  std::uint64_t next_seq();

  dds::Participant& participant_;
  std::string unit_;
  std::string source_;
  eprosima::fastdds::dds::DataReader* acks_ = nullptr;
  eprosima::fastdds::dds::DataWriter* commands_ = nullptr;
  std::mutex one_at_a_time_;
  std::uint64_t last_seq_ = 0;
};

}  // namespace granflow::granview
