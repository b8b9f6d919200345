// wait_for_last_sample: reads the newest sample of a unit's transient-local
// topic (state/boundary, status): a reader that joins late gets the last one
// the daemon wrote.
#pragma once

#include <algorithm>
#include <string>

#include "dds/participant.hh"
#include "granctl/connection.hh"

namespace granflow::granctl {

enum class SampleWait {
  received,   ///< `out` holds the newest sample
  no_writer,  ///< no daemon's writer matched before the deadline
  no_sample,  ///< a writer matched but sent nothing before the deadline
};

template <class Sample>
SampleWait wait_for_last_sample(dds::Participant& participant, const std::string& unit, dds::TopicKind kind,
                                const Deadline& deadline, Sample& out) {
  namespace fdds = eprosima::fastdds::dds;
  fdds::DataReader* reader = participant.create_reader(unit, kind);
  fdds::SampleInfo info;
  Sample sample;
  bool received = false;
  for (;;) {
    while (reader->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK)
      if (info.valid_data) {
        out = sample;
        received = true;
      }
    if (received) return SampleWait::received;
    if (deadline.expired()) break;
    reader->wait_for_unread_message(eprosima::fastrtps::Duration_t(static_cast<long double>(std::min(deadline.remaining(), 0.2))));
  }
  fdds::SubscriptionMatchedStatus matched{};
  reader->get_subscription_matched_status(matched);
  return matched.current_count > 0 ? SampleWait::no_sample : SampleWait::no_writer;
}

}  // namespace granflow::granctl
