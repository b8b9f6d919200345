// Player: plays a Playlist onto a unit's topics with the topics' own QoS
// (dds/topic_qos.hh), so a dashboard or granctl cannot tell it from the live
// daemon but by Status.health = "replay". Event k is due at
//   anchor_wall + (at_k - anchor_at) / rate,
// re-anchored at every resume, step, seek and loop, so a pause never makes
// the replay rush to catch up. The next frame is read from the file before
// it is due, so reading costs no timing. Control: ReplayCommands on
// cmd/replay (answered on ack/replay), and keys when stdin is a terminal.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "dds/command_validation.hh"
#include "dds/match_counter.hh"
#include "dds/participant.hh"
#include "dds/reply_inbox.hh"
#include "granflow.h"
#include "granreplay/playlist.hh"
#include "granreplay/recording.hh"
#include "granreplay/replay_options.hh"
#include "granreplay/terminal_keys.hh"

namespace granflow::granreplay {

class Player {
 public:
  using Clock = std::chrono::steady_clock;

  /// Opens the participant and the writers. Throws ConfigError (DDS config), UsageError (selection).
  Player(const Recording& recording, const PlayOptions& options, const dds::TransportConfig& transport);
  ~Player();

  /// Plays until the end (without --loop / --hold), q, or `stop`. Returns the exit code (0).
  int run(const std::atomic<bool>& stop);

  const std::string& unit() const { return unit_; }

 private:
  // Control: each returns "" when done, else why not.
  std::string pause();
  std::string resume();
  std::string step();
  std::string seek(double sim_time);
  void handle_commands();
  void handle_keys(bool& quit);
  void answer(const granflow::ReplayCommand& command, const std::string& reason);

  // Publishing.
  void publish(const ReplayEvent& event);
  void publish_frame(size_t index);
  void publish_status_row(const RecordedStatus& row);
  void publish_current_status();  ///< the newest status (recorded or made up) with the replay's state now
  void publish_made_up_state(size_t frame);
  void anchor(double at);  ///< event at `at` (recorded s) is due now
  Clock::time_point due(const ReplayEvent& event) const;
  double current_sim_time() const;
  void prefetch();  ///< reads the next frame to publish into next_frame_
  void progress(bool force);
  void say(const std::string& line);  ///< a message on stderr (clears the progress line first)
  void flush_writers();

  const Recording& recording_;
  PlayOptions options_;
  std::string unit_, file_name_;
  double seconds_per_tau_ = 0;
  Playlist playlist_;

  dds::ReplyInbox<granflow::ReplayCommand> inbox_;        ///< before participant_: outlives the reader it listens to
  dds::MatchCounter fields_readers_;
  std::unique_ptr<dds::Participant> participant_;
  eprosima::fastdds::dds::DataWriter* fields_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* status_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* state_writer_ = nullptr;
  eprosima::fastdds::dds::DataWriter* ack_writer_ = nullptr;
  eprosima::fastdds::dds::DataReader* command_reader_ = nullptr;
  dds::SeqHistory seqs_;
  std::unique_ptr<TerminalKeys> keys_;

  // Where the replay is.
  size_t position_ = 0;                 ///< next event of playlist_.events() to publish
  std::optional<size_t> last_frame_;    ///< recording index of the last frame published
  std::optional<RecordedStatus> last_status_;  ///< newest status row published (recorded or made up)
  std::optional<RecordedState> last_made_up_state_;  ///< newest state made from the scene
  bool paused_ = false;
  bool at_end_ = false;                 ///< --hold: all played, waiting for seek
  Clock::time_point started_, anchor_wall_;
  double anchor_at_ = 0, last_at_ = 0;  ///< recorded s
  Clock::time_point next_made_up_status_;
  long frames_published_ = 0, loops_ = 0;

  granflow::FieldFrame next_frame_;     ///< prefetched
  std::optional<size_t> next_frame_index_;

  bool bar_ = false;                    ///< progress redrawn on a terminal line
  bool bar_open_ = false;
  Clock::time_point last_progress_;
};

}  // namespace granflow::granreplay
