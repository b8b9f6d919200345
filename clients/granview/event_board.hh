// EventBoard: the newest Server-Sent Event of each kind (per unit: frame,
// status, state; and the unit list), shared by every browser stream. The
// bridge publishes; each stream takes what is newer than what it last sent.
// Latest-only: a stream that falls behind skips the events it missed and
// gets only the newest of each kind, so a slow or closed browser costs the
// publisher nothing (publish never waits for a reader).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace granflow::granview {

class EventBoard {
 public:
  /// Replaces the event under `key` (e.g. "silo/frame") with `event`: the
  /// complete SSE text ("event: ...\ndata: ...\n\n").
  void publish(const std::string& key, std::string event);

  /// Waits up to `timeout` for events newer than `seen` (a generation this
  /// board returned before; 0 = everything), then returns them (oldest first)
  /// and moves `seen` on. Empty after a timeout or once closed.
  std::vector<std::shared_ptr<const std::string>> take_newer(std::uint64_t& seen, std::chrono::milliseconds timeout);

  /// Wakes every waiting stream; take_newer returns at once from now on.
  void close();
  bool closed() const;

 private:
  struct Entry {
    std::uint64_t generation = 0;  ///< when it was published
    std::shared_ptr<const std::string> event;
  };
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::string, Entry> entries_;
  std::uint64_t generation_ = 0;
  bool closed_ = false;
};

}  // namespace granflow::granview
