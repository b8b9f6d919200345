#include "granreplay/replay_inbox.hh"

#include <algorithm>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

namespace granflow::granreplay {

ReplayInbox::ReplayInbox() {
  // A new match may release held commands: wake the loop to look.
  ack_readers_.on_change([this] {
    { std::lock_guard lock(mutex_); }
    changed_.notify_all();
  });
}

void ReplayInbox::on_data_available(eprosima::fastdds::dds::DataReader* reader) {
  granflow::ReplayCommand command;
  eprosima::fastdds::dds::SampleInfo info;
  bool any = false;
  while (reader->take_next_sample(&command, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    std::lock_guard lock(mutex_);
    queue_.push_back({command, dds::sender_of(info), Clock::now()});
    any = true;
  }
  if (any) changed_.notify_all();
}

bool ReplayInbox::released(const Queued& q, Clock::time_point now) const {
  return now - q.arrived >= kReplyWait || ack_readers_.has_reader_of(q.sender);
}

std::deque<granflow::ReplayCommand> ReplayInbox::take() {
  const auto now = Clock::now();
  std::lock_guard lock(mutex_);
  std::deque<granflow::ReplayCommand> out;
  std::deque<Queued> held;
  for (Queued& q : queue_) {
    if (released(q, now))
      out.push_back(std::move(q.command));
    else
      held.push_back(std::move(q));
  }
  queue_.swap(held);
  return out;
}

void ReplayInbox::wait_until(Clock::time_point deadline) {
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

}  // namespace granflow::granreplay
