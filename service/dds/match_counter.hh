// MatchCounter: counts the matched readers of a writer (publication matched
// status), so a publisher can skip assembling samples nobody reads.
#pragma once

#include <atomic>

#include <fastdds/dds/publisher/DataWriterListener.hpp>

namespace granflow::dds {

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

}  // namespace granflow::dds
