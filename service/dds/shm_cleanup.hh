// Stale Fast DDS shared-memory files: a process killed without closing its
// participant leaves its segment (/dev/shm/fastrtps_<16 id chars>, up to the
// segment size) and port files (fastrtps_port<N>, sem.fastrtps_port<N>_mutex)
// behind. Fast DDS 2.9 pairs each with a lock file (<name>_el, <name>_sl)
// that the owner holds with flock() while it lives, so a lock file nobody
// holds marks a stale set. The same rule as Fast DDS's `fastdds shm clean`.
#pragma once

#include <string>

namespace granflow::dds {

struct ShmCleanup {
  int segments = 0;  ///< stale segments removed (segment + lock file)
  int ports = 0;     ///< stale ports removed (port, lock and mutex files)
  int in_use = 0;    ///< lock files held by a live process (left alone)
};

/// Removes the stale sets in `dir` whose lock file is older than
/// `min_age_seconds` (a participant starting this instant creates its lock
/// file just before it locks it: the age keeps us off it). Never throws.
ShmCleanup clean_stale_shared_memory(const std::string& dir = "/dev/shm", double min_age_seconds = 2.0);

}  // namespace granflow::dds
