// CommandInbox: the listener of the cmd/boundary reader. Fast DDS calls it on
// its own thread; it only queues the commands. The step loop takes them
// between steps (and waits on it when it has nothing to step). A command is
// released once its sender can hear the answer: the ack writer has matched a
// reader of the sender's participant (acks are volatile; see
// dds/reply_readers.hh), or kReplyWait has passed since it arrived.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>

#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "dds/reply_readers.hh"
#include "granflow.h"

namespace granflow {

class CommandInbox : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Clock = std::chrono::steady_clock;
  /// Longest a command waits for its sender's ack reader to be matched.
  static constexpr auto kReplyWait = std::chrono::seconds(2);

  CommandInbox();
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;

  /// The listener to install on the ack writer (it tracks whom acks reach).
  dds::ReplyReaders& ack_readers() { return ack_readers_; }
  /// The oldest `max` released commands (all of them if fewer), oldest first.
  std::deque<granflow::BoundaryCommand> take(std::size_t max);
  /// Waits until a command is released or `deadline`.
  void wait_until(Clock::time_point deadline);

 private:
  /// A command with who sent it and when it arrived.
  struct Queued {
    granflow::BoundaryCommand command;
    dds::ReplyReaders::ParticipantId sender;
    Clock::time_point arrived;
  };
  bool released(const Queued& q, Clock::time_point now) const;
  bool any_released_locked(Clock::time_point now) const;  ///< mutex_ held
  Clock::time_point next_timeout_locked() const;          ///< mutex_ held; max() if none waits

  dds::ReplyReaders ack_readers_;
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::deque<Queued> queue_;
};

/// Counts the matched readers of a writer (publication matched status), so
/// the loop can skip assembling samples nobody reads.
class MatchCounter : public eprosima::fastdds::dds::DataWriterListener {
 public:
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override {
    readers_ = status.current_count;
  }
  int readers() const { return readers_; }

 private:
  std::atomic<int> readers_{0};
};

}  // namespace granflow
