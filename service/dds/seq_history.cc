#include "dds/seq_history.hh"

#include <algorithm>

namespace granflow::dds {

SeqHistory::SeqHistory(std::size_t capacity) : capacity_(std::max<std::size_t>(1, capacity)) {}

uint64_t SeqHistory::last(const std::string& source) const {
  const auto it = index_.find(source);
  return it == index_.end() ? 0 : it->second->second;
}

void SeqHistory::record(const std::string& source, uint64_t seq) {
  if (const auto it = index_.find(source); it != index_.end()) {
    recent_.splice(recent_.begin(), recent_, it->second);  // now the most recent
    it->second->second = std::max(it->second->second, seq);
    return;
  }
  if (index_.size() >= capacity_) {
    index_.erase(recent_.back().first);
    recent_.pop_back();
    ++forgotten_;
  }
  recent_.emplace_front(source, seq);
  index_.emplace(source, recent_.begin());
}

void SeqHistory::clear() {
  index_.clear();
  recent_.clear();
}

}  // namespace granflow::dds
