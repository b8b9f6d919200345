// Stale Fast DDS shared-memory segments: a process killed without closing its
// participant leaves its segment (/dev/shm/fastrtps_<16 id chars>, up to the
// segment size) behind. Fast DDS 2.9 pairs each with a lock file <name>_el
// that the owner holds with flock() while it lives, so a lock file nobody
// holds marks a stale segment: the rule of Fast DDS's `fastdds shm clean`.
// Port files (fastrtps_port<N>) are left alone: their names are reused by
// every new participant of a domain (a stale-looking port may be reopened
// this instant), and Fast DDS checks and regenerates zombie ports itself.
#pragma once

#include <string>

namespace granflow::dds {

struct ShmCleanup {
  int segments = 0;  ///< stale segments removed (segment + lock file)
  int in_use = 0;    ///< segments held by a live process, or too new to judge (left alone)
};

/// Removes the stale segments in `dir` whose lock file is older than
/// `min_age_seconds` (a participant starting this instant creates its lock
/// file just before it locks it: the age keeps us off it). Never throws.
ShmCleanup clean_stale_shared_memory(const std::string& dir = "/dev/shm", double min_age_seconds = 2.0);

}  // namespace granflow::dds
