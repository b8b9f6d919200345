// CommandInbox: the listener of the cmd/boundary reader. Fast DDS calls it on
// its own thread; it only queues the commands. The step loop takes them
// between steps (and waits on it when it has nothing to step).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>

#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>

#include "granflow.h"

namespace granflow {

class CommandInbox : public eprosima::fastdds::dds::DataReaderListener {
 public:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;

  /// The oldest `max` commands queued so far (all of them if fewer), oldest first.
  std::deque<granflow::BoundaryCommand> take(std::size_t max);
  /// Waits until a command is queued or `deadline`.
  void wait_until(std::chrono::steady_clock::time_point deadline);

 private:
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::deque<granflow::BoundaryCommand> queue_;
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
