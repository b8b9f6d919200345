// SampleHandoff<T>: a publisher thread for one large sample type (FieldFrame,
// ParticleFrame), so the step loop never waits for serialisation or a slow
// reader. The loop fills a staging sample only when the thread is free and
// swaps it in; a busy thread means the frame is dropped (a slow reader costs
// frames, not steps). The two samples' sequences keep their capacity.
#pragma once

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <utility>

#include <fastdds/dds/publisher/DataWriter.hpp>

namespace granflow {

template <class T>
class SampleHandoff {
 public:
  explicit SampleHandoff(eprosima::fastdds::dds::DataWriter* writer) : writer_(writer), thread_([this] { loop(); }) {}
  ~SampleHandoff() { stop(); }
  SampleHandoff(const SampleHandoff&) = delete;
  SampleHandoff& operator=(const SampleHandoff&) = delete;

  /// If the thread is free: `fill(sample)` in the caller's thread, then hand
  /// the sample over and return true. Otherwise count a dropped frame.
  template <class Fill>
  bool offer(Fill&& fill) {
    {
      std::lock_guard lock(mutex_);
      if (busy_ || stopping_) {
        ++dropped_;
        return false;
      }
    }
    fill(staging_);  // only this thread touches staging_
    {
      std::lock_guard lock(mutex_);
      std::swap(staging_, sending_);
      busy_ = true;
    }
    wake_.notify_one();
    return true;
  }

  /// Finishes the sample being written and joins the thread. Idempotent.
  void stop() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_one();
    if (thread_.joinable()) thread_.join();
  }

  long written() const { return written_; }  ///< samples written
  long dropped() const { return dropped_; }  ///< offers refused because the thread was busy
  long failed() const { return failed_; }    ///< writes Fast DDS refused

 private:
  void loop() {
    std::unique_lock lock(mutex_);
    for (;;) {
      wake_.wait(lock, [this] { return busy_ || stopping_; });
      if (!busy_) return;  // stopping with nothing to send
      lock.unlock();
      if (writer_->write(&sending_)) ++written_;
      else ++failed_;
      lock.lock();
      busy_ = false;
      if (stopping_) return;
    }
  }

  eprosima::fastdds::dds::DataWriter* writer_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool busy_ = false;      ///< sending_ holds a sample the thread has not finished writing
  bool stopping_ = false;
  T staging_, sending_;
  std::atomic<long> written_{0}, dropped_{0}, failed_{0};
  std::thread thread_;  ///< last: started once the rest is constructed
};

}  // namespace granflow
