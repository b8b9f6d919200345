#include "daemon/command_inbox.hh"

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

namespace granflow {

void CommandInbox::on_data_available(eprosima::fastdds::dds::DataReader* reader) {
  granflow::BoundaryCommand command;
  eprosima::fastdds::dds::SampleInfo info;
  bool any = false;
  while (reader->take_next_sample(&command, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    std::lock_guard lock(mutex_);
    queue_.push_back(command);
    any = true;
  }
  if (any) arrived_.notify_one();
}

std::deque<granflow::BoundaryCommand> CommandInbox::take(std::size_t max) {
  std::lock_guard lock(mutex_);
  std::deque<granflow::BoundaryCommand> out;
  if (queue_.size() <= max) {
    out.swap(queue_);
  } else {
    out.assign(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(max));
    queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(max));
  }
  return out;
}

void CommandInbox::wait_until(std::chrono::steady_clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  arrived_.wait_until(lock, deadline, [this] { return !queue_.empty(); });
}

}  // namespace granflow
