#include "dds/reply_readers.hh"

#include <algorithm>

#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/rtps/common/InstanceHandle.h>

namespace granflow::dds {

namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

void ReplyReaders::on_publication_matched(fdds::DataWriter*, const fdds::PublicationMatchedStatus& status) {
  const rtps::GUID_t reader = rtps::iHandle2GUID(status.last_subscription_handle);
  std::function<void()> notify;
  {
    std::lock_guard lock(mutex_);
    if (status.current_count_change > 0) {
      readers_.push_back(reader);
    } else if (status.current_count_change < 0) {
      auto at = std::find(readers_.begin(), readers_.end(), reader);
      if (at != readers_.end()) readers_.erase(at);
    }
    notify = notify_;
  }
  changed_.notify_all();
  if (notify) notify();
}

bool ReplyReaders::matched_locked(const ParticipantId& participant) const {
  return std::any_of(readers_.begin(), readers_.end(),
                     [&](const rtps::GUID_t& r) { return r.guidPrefix == participant; });
}

bool ReplyReaders::has_reader_of(const ParticipantId& participant) const {
  std::lock_guard lock(mutex_);
  return matched_locked(participant);
}

bool ReplyReaders::wait_for_reader_of(const ParticipantId& participant, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  return changed_.wait_for(lock, timeout, [&] { return matched_locked(participant); });
}

void ReplyReaders::on_change(std::function<void()> notify) {
  std::lock_guard lock(mutex_);
  notify_ = std::move(notify);
}

ReplyReaders::ParticipantId sender_of(const fdds::SampleInfo& info) {
  return rtps::iHandle2GUID(info.publication_handle).guidPrefix;
}

}  // namespace granflow::dds
