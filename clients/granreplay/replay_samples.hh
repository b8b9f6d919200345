// The Status and BoundaryState a replay publishes. Recorded rows (v2) are
// republished as they were, under the replay's unit, except that Status
// says health "replay" (a dashboard must not mistake a replay for a live
// model), health_message names the file and the recorded health, wall_time
// counts the replay's own seconds, and the pace figures are scaled by the
// replay rate (what a viewer sees go by). A recording without such rows
// (v1) gets them made from its frames and scene: a Status with the frame's
// sim time, step and particle counts, a BoundaryState from the scene.
#pragma once

#include <optional>
#include <string>

#include "granflow.h"
#include "granreplay/playlist.hh"
#include "granreplay/recording.hh"

namespace granflow::granreplay {

/// What the replay itself is doing, for the Status it publishes.
struct ReplayInfo {
  std::string unit;         ///< the unit it publishes as
  std::string file;         ///< the recording's file name (no directory)
  double rate = 1;          ///< replay seconds per recorded second, inverted: 2 = twice as fast
  bool paused = false;      ///< paused (by command, key, --start-paused or at the end with --hold)
  double wall_seconds = 0;  ///< s since granreplay started
};

/// The Status for recorded row `recorded`, as the replay publishes it.
granflow::Status replay_status(const RecordedStatus& recorded, const ReplayInfo& info);

/// A Status row made from frame `index` (no /status in the file): sim time,
/// steps, particles in and out, the discharge rate over the last ~1 tau of
/// frames and the pace at which the replay shows them.
RecordedStatus status_from_frame(const Recording& recording, const Playlist& playlist, size_t index,
                                 double seconds_per_tau);

/// The BoundaryState for recorded row `recorded` under `unit`.
granflow::BoundaryState replay_state(const RecordedState& recorded, const std::string& unit);

/// A BoundaryState row made from the scene at frame `index` (no /state in
/// the file): the orifice and plate of a run without commands; nullopt if
/// the scene text does not load.
std::optional<RecordedState> state_from_scene(const Recording& recording, size_t index);

}  // namespace granflow::granreplay
