// Playlist: what a replay publishes and when, in recorded seconds: the
// selected frames and the recorded Status and BoundaryState rows between
// them, merged in the order they were recorded. A frame's recorded time is
// its /frames/wall_time (v2) or, without one (v1, `granflow run`), its sim
// time since the first frame times seconds per tau at the bead size. Times
// are made non-decreasing (a step back in a recording would stall a replay).
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "granreplay/recording.hh"

namespace granflow::granreplay {

/// One sample to publish.
struct ReplayEvent {
  enum class Kind { state, status, frame };
  Kind kind = Kind::frame;
  size_t index = 0;  ///< row in the recording's frames / status / state
  double at = 0;     ///< recorded seconds since the recording started
};

/// Which part of a recording to play and how to time it.
struct PlaylistOptions {
  double start_offset = 0;     ///< tau after the first frame's sim time: the first frame played
  std::optional<double> end;   ///< tau after the first frame's sim time: the last frame played
  double seconds_per_tau = 0;  ///< > 0: wall seconds per tau, for recordings without wall times
};

class Playlist {
 public:
  /// Throws UsageError when the options select no frame.
  Playlist(const Recording& recording, const PlaylistOptions& options);

  const std::vector<ReplayEvent>& events() const { return events_; }
  /// Recorded seconds of each frame of the recording (not only the selected ones).
  const std::vector<double>& frame_at() const { return frame_at_; }
  size_t first_frame() const { return first_frame_; }  ///< recording index of the first frame played
  size_t last_frame() const { return last_frame_; }    ///< recording index of the last frame played
  size_t frames() const { return last_frame_ - first_frame_ + 1; }
  /// Recorded seconds from the first to the last frame played.
  double span() const { return frame_at_[last_frame_] - frame_at_[first_frame_]; }

  /// The events to publish before the first frame: the newest Status and
  /// BoundaryState recorded at or before it (events() holds those after it).
  const std::vector<ReplayEvent>& prelude() const { return prelude_; }
  /// Position in events() of the frame event of recording frame `index`, if played.
  std::optional<size_t> position_of_frame(size_t index) const;
  /// The first frame played whose sim time is at or after `sim_time` (tau);
  /// nullopt if every frame played is before it.
  std::optional<size_t> frame_at_or_after(const Recording& recording, double sim_time) const;
  /// The newest state and status events at or before position `position`
  /// (what a viewer should hold when the replay jumps there).
  std::vector<ReplayEvent> context_at(size_t position) const;

 private:
  std::vector<ReplayEvent> events_, prelude_;
  std::vector<double> frame_at_;
  std::vector<size_t> frame_position_;  ///< per recording frame: position in events_, or npos
  size_t first_frame_ = 0, last_frame_ = 0;
};

}  // namespace granflow::granreplay
