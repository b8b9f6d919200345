// Packing cache: generated packings stored on disk by their request (container,
// fill height, packing parameters, seed, generator version), so tests and
// repeated runs do not regenerate them. One binary file per request,
// `packing-<hash>.bin` in the cache directory: a magic and version, the request
// itself, the particle count, the arrays x y z diameter (double) and id (int64),
// and an FNV-1a checksum of all of it (native little-endian). A file that is
// short, corrupt, of another version or of another request is regenerated and
// rewritten, never trusted. Writing is best effort (a temporary file renamed
// into place); a cache that cannot be written only costs time.
#pragma once

#include <string>

#include "model/packing/packing_generator.hh"
#include "model/discrete/particles.hh"
#include "model/scene.hh"

namespace granflow {

/// Where packings are cached: $GRANFLOW_CACHE, else $HOME/.cache/granflow,
/// else "" (no cache).
std::string default_packing_cache_dir();

/// The cache file of `request` in `dir`.
std::string packing_cache_file(const PackingRequest& request, const std::string& dir);

/// The packing of `request`: read from the cache in `dir` when a valid entry
/// exists, else generated and stored there (`dir` created if needed; "" = no
/// cache). `hit` (optional) says whether it came from the cache.
Particles cached_packing(const PackingRequest& request, const std::string& dir, bool* hit = nullptr);

/// The initial particles of a scene: [packing] source "generate" (through the
/// cache in `cache_dir` when packing.cache is on) or the packing file it names,
/// checked against the container. Throws DataError for a bad packing file.
Particles initial_packing(const Scene& scene, const std::string& cache_dir);

}  // namespace granflow
