// ReplayInbox: the listener of granreplay's cmd/replay reader. Fast DDS calls
// it on its own thread; it only queues the commands, and the replay loop
// takes them between samples. As granflowd's CommandInbox, a command is
// released once its sender can hear the answer (the ack writer has matched
// a reader of the sender's participant: acks are volatile, see
// dds/reply_readers.hh) or kReplyWait after it arrived. The loop sleeps on
// wait_until(), which returns early when a command is released.
#pragma once

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>

#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "dds/reply_readers.hh"
#include "granflow.h"

namespace granflow::granreplay {

class ReplayInbox : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Clock = std::chrono::steady_clock;
  /// Longest a command waits for its sender's ack reader to be matched.
  static constexpr auto kReplyWait = std::chrono::seconds(2);

  ReplayInbox();
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;

  /// The listener to install on the ack/replay writer.
  dds::ReplyReaders& ack_readers() { return ack_readers_; }
  /// The released commands, oldest first.
  std::deque<granflow::ReplayCommand> take();
  /// Waits until a command is released or `deadline`.
  void wait_until(Clock::time_point deadline);

 private:
  struct Queued {
    granflow::ReplayCommand command;
    dds::ReplyReaders::ParticipantId sender;
    Clock::time_point arrived;
  };
  bool released(const Queued& q, Clock::time_point now) const;

  dds::ReplyReaders ack_readers_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Queued> queue_;
};

}  // namespace granflow::granreplay
