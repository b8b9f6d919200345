// UnitFeed: everything granview holds for one unit: its DDS readers
// (fields, status, state), its command channel, the last minutes of its
// Status, and the newest state and status as JSON for the HTTP API. The
// bridge thread polls it; HTTP threads read its JSON and send commands.
#pragma once

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "dds/participant.hh"
#include "granview/command_channel.hh"
#include "granview/event_board.hh"
#include "granview/status_history.hh"

namespace granflow::granview {

class UnitFeed {
 public:
  /// Creates the unit's readers and, `with_commands`, its command channel on
  /// `participant` (throws dds::PermissionDenied if the DDS-Security
  /// permissions refuse the command writer).
  UnitFeed(dds::Participant& participant, std::string unit, bool with_commands);
  ~UnitFeed();
  UnitFeed(const UnitFeed&) = delete;
  UnitFeed& operator=(const UnitFeed&) = delete;

  const std::string& name() const { return name_; }

  /// Takes the newest status and state (if any arrived) into the history,
  /// the JSON copies and `board`; with `frame_due`, also the newest
  /// FieldFrame (the reader keeps only the last one), encoded once for all
  /// browsers. Returns true if a frame was published.
  bool poll(EventBoard& board, bool frame_due);

  /// The newest BoundaryState / Status as JSON ("" before the first one).
  std::string state_json() const;
  std::string status_json() const;
  std::string history_json() const { return history_.json(name_); }

  /// The command channel; null when made without (--read-only, or not permitted).
  CommandChannel* commands() { return commands_.get(); }

 private:
  dds::Participant& participant_;
  std::string name_;
  eprosima::fastdds::dds::DataReader* fields_ = nullptr;
  eprosima::fastdds::dds::DataReader* status_ = nullptr;
  eprosima::fastdds::dds::DataReader* state_ = nullptr;
  std::unique_ptr<CommandChannel> commands_;
  StatusHistory history_;
  mutable std::mutex json_mutex_;
  std::string state_json_, status_json_;
};

/// The SSE text of one event: "event: <name>\ndata: <json>\n\n".
std::string sse_event(const std::string& name, const std::string& json);

}  // namespace granflow::granview
