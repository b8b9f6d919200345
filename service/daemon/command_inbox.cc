#include "daemon/command_inbox.hh"

#include <algorithm>

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

namespace granflow {

CommandInbox::CommandInbox() {
  // A new match may release held commands: wake the loop to look.
  ack_readers_.on_change([this] {
    { std::lock_guard lock(mutex_); }
    arrived_.notify_one();
  });
}

void CommandInbox::on_data_available(eprosima::fastdds::dds::DataReader* reader) {
  granflow::BoundaryCommand command;
  eprosima::fastdds::dds::SampleInfo info;
  bool any = false;
  while (reader->take_next_sample(&command, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    std::lock_guard lock(mutex_);
    queue_.push_back({command, dds::sender_of(info), Clock::now()});
    any = true;
  }
  if (any) arrived_.notify_one();
}

bool CommandInbox::released(const Queued& q, Clock::time_point now) const {
  return now - q.arrived >= kReplyWait || ack_readers_.has_reader_of(q.sender);
}

bool CommandInbox::any_released_locked(Clock::time_point now) const {
  return std::any_of(queue_.begin(), queue_.end(), [&](const Queued& q) { return released(q, now); });
}

CommandInbox::Clock::time_point CommandInbox::next_timeout_locked() const {
  auto next = Clock::time_point::max();
  for (const Queued& q : queue_) next = std::min(next, q.arrived + kReplyWait);
  return next;
}

std::deque<granflow::BoundaryCommand> CommandInbox::take(std::size_t max) {
  const auto now = Clock::now();
  std::lock_guard lock(mutex_);
  std::deque<granflow::BoundaryCommand> out;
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

void CommandInbox::wait_until(Clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  for (;;) {
    const auto now = Clock::now();
    if (now >= deadline || any_released_locked(now)) return;
    arrived_.wait_until(lock, std::min(deadline, next_timeout_locked()));
  }
}

}  // namespace granflow
