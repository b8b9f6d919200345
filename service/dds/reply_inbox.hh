// ReplyInbox<Command>: the listener of a command reader whose commands are
// answered on a volatile ack topic (granflowd's cmd/boundary, granreplay's
// cmd/replay). Fast DDS calls it on its own thread; it only queues the
// commands, and the owner's loop takes them between its steps or samples.
// A command is released once its sender can hear the answer: the ack
// writer has matched a reader of the sender's participant (see
// reply_readers.hh), or kReplyWait has passed since it arrived. The loop
// sleeps on wait_until(), which returns early when a command is released.
#pragma once

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <limits>
#include <mutex>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "dds/reply_readers.hh"

namespace granflow::dds {

template <typename Command>
class ReplyInbox : public eprosima::fastdds::dds::DataReaderListener {
 public:
  using Clock = std::chrono::steady_clock;
  /// Longest a command waits for its sender's ack reader to be matched.
  static constexpr auto kReplyWait = std::chrono::seconds(2);

  ReplyInbox() {
    // A new match may release held commands: wake the loop to look.
    ack_readers_.on_change([this] {
      { std::lock_guard lock(mutex_); }
      changed_.notify_all();
    });
  }

  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override {
    Command command;
    eprosima::fastdds::dds::SampleInfo info;
    bool any = false;
    while (reader->take_next_sample(&command, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard lock(mutex_);
      queue_.push_back({command, sender_of(info), Clock::now()});
      any = true;
    }
    if (any) changed_.notify_all();
  }

  /// The listener to install on the ack writer (it tracks whom acks reach).
  ReplyReaders& ack_readers() { return ack_readers_; }

  /// The oldest `max` released commands (all of them if fewer), oldest first.
  std::deque<Command> take(std::size_t max = std::numeric_limits<std::size_t>::max()) {
    const auto now = Clock::now();
    std::lock_guard lock(mutex_);
    std::deque<Command> out;
    std::deque<Queued> held;
    for (Queued& q : queue_) {
      if (out.size() < max && released(q, now))
        out.push_back(std::move(q.command));
      else
        held.push_back(std::move(q));
    }
    queue_.swap(held);
    return out;
  }

  /// Waits until a command is released or `deadline`.
  void wait_until(Clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    for (;;) {
      const auto now = Clock::now();
      if (now >= deadline ||
          std::any_of(queue_.begin(), queue_.end(), [&](const Queued& q) { return released(q, now); }))
        return;
      auto until = deadline;
      for (const Queued& q : queue_) until = std::min(until, q.arrived + kReplyWait);
      changed_.wait_until(lock, until);
    }
  }

 private:
  /// A command with who sent it and when it arrived.
  struct Queued {
    Command command;
    ReplyReaders::ParticipantId sender;
    Clock::time_point arrived;
  };
  bool released(const Queued& q, Clock::time_point now) const {
    return now - q.arrived >= kReplyWait || ack_readers_.has_reader_of(q.sender);
  }

  ReplyReaders ack_readers_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Queued> queue_;
};

}  // namespace granflow::dds
