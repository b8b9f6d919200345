// ReplyReaders: which readers a reply writer (ack/boundary) is matched with,
// by participant. Replies are volatile, so an ack written before the
// writer has matched the requester's ack reader is lost. Discovery is
// asymmetric: a client sees the daemon's endpoints matched and sends its
// command while the daemon's ack writer may not have matched the client's
// reader yet (seen under CI load). The replier holds the answer until
// has_reader_of(the requester's participant) or a bounded wait ran out.
#pragma once

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <vector>

#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/rtps/common/Guid.h>

namespace granflow::dds {

class ReplyReaders : public eprosima::fastdds::dds::DataWriterListener {
 public:
  using ParticipantId = eprosima::fastrtps::rtps::GuidPrefix_t;

  void on_publication_matched(eprosima::fastdds::dds::DataWriter* writer,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& status) override;

  /// Whether a reader of `participant` is matched now.
  bool has_reader_of(const ParticipantId& participant) const;
  /// Waits up to `timeout` for a reader of `participant`; whether one is matched.
  bool wait_for_reader_of(const ParticipantId& participant, std::chrono::milliseconds timeout) const;
  /// Called (on Fast DDS's thread) after every match change, e.g. to wake a loop.
  void on_change(std::function<void()> notify);

 private:
  bool matched_locked(const ParticipantId& participant) const;  ///< mutex_ held

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  std::vector<eprosima::fastrtps::rtps::GUID_t> readers_;  ///< matched now
  std::function<void()> notify_;
};

/// The participant that wrote the sample described by `info`.
ReplyReaders::ParticipantId sender_of(const eprosima::fastdds::dds::SampleInfo& info);

}  // namespace granflow::dds
