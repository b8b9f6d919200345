#include "granview/event_board.hh"

#include <algorithm>

namespace granflow::granview {

void EventBoard::publish(const std::string& key, std::string event) {
  auto shared = std::make_shared<const std::string>(std::move(event));
  {
    std::lock_guard lock(mutex_);
    Entry& entry = entries_[key];
    entry.generation = ++generation_;
    entry.event = std::move(shared);
  }
  changed_.notify_all();
}

std::vector<std::shared_ptr<const std::string>> EventBoard::take_newer(std::uint64_t& seen,
                                                                       std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return closed_ || generation_ > seen; });
  std::vector<std::shared_ptr<const std::string>> out;
  if (closed_) return out;
  std::vector<const Entry*> newer;
  for (const auto& [key, entry] : entries_)
    if (entry.generation > seen) newer.push_back(&entry);
  std::sort(newer.begin(), newer.end(), [](const Entry* a, const Entry* b) { return a->generation < b->generation; });
  for (const Entry* entry : newer) out.push_back(entry->event);
  seen = generation_;
  return out;
}

void EventBoard::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
}

bool EventBoard::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

}  // namespace granflow::granview
