// session_info: the text `granreplay info` prints about a recording: what
// wrote it, the scene, the grid, the frames and how long they last (sim time
// and wall time), the commands the daemon received with their fate, and a
// summary of the recorded Status (health counts, real-time factor, discharge).
#pragma once

#include <string>

#include "granreplay/recording.hh"

namespace granflow::granreplay {

/// The report for `recording`; `seconds_per_tau` times a recording without
/// wall times. Reads the first and last frame's fields (so a damaged file is
/// found here: DataError).
std::string session_info(const Recording& recording, double seconds_per_tau);

}  // namespace granflow::granreplay
