// SeqHistory: the highest seq each command source has used (DESIGN.md §4:
// a seq at or below it is a duplicate), for the most recently heard sources
// only. Every granctl run is a new source ("granctl@host:pid"), and anyone
// on the domain can invent sources, so the history is an LRU of at most
// `capacity` sources: a source that has been silent while `capacity` others
// sent commands is forgotten, and its next command is judged as a new
// source's (docs/daemon.md, "Commands").
#pragma once

#include <cstddef>
#include <cstdint>
#include <list>
#include <string>
#include <unordered_map>
#include <utility>

namespace granflow::dds {

class SeqHistory {
 public:
  /// Sources remembered by default: far more than the operators and
  /// dashboards of one silo, ~1 MB at the longest source a command may name.
  static constexpr std::size_t kDefaultCapacity = 4096;

  explicit SeqHistory(std::size_t capacity = kDefaultCapacity);

  /// The highest seq seen from `source`; 0 if nothing was seen (or it was forgotten).
  uint64_t last(const std::string& source) const;
  /// Records `seq` from `source` (the highest stays) and makes `source` the
  /// most recently heard; forgets the least recently heard past the capacity.
  void record(const std::string& source, uint64_t seq);
  void clear();

  std::size_t size() const { return index_.size(); }
  std::size_t capacity() const { return capacity_; }
  /// Sources forgotten since the start (evicted as least recently heard).
  uint64_t forgotten() const { return forgotten_; }

 private:
  using Entry = std::pair<std::string, uint64_t>;  ///< source, highest seq
  std::size_t capacity_;
  std::list<Entry> recent_;  ///< most recently heard first
  std::unordered_map<std::string, std::list<Entry>::iterator> index_;
  uint64_t forgotten_ = 0;
};

}  // namespace granflow::dds
