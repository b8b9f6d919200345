// Checkpoint files: the full model state (model/model_state.hh) and the scene
// it runs, in one HDF5 file of granflow's own format (root attributes
// format = "granflow-checkpoint", format_version = 1), from which a run
// continues with the same bits as the uninterrupted one. Layout:
// docs/checkpoint.md.
//
// Writing is atomic: the file is written under a temporary name in the same
// directory, synced, then renamed over the final name, so a process killed
// mid-write never leaves a broken checkpoint under that name (at most a
// "*.tmp-<pid>" file); with GRANFLOW_WRITE_JOURNAL set, each write is
// journalled before it starts and after the rename (io/write_journal.hh).
// Reading checks everything before anything runs: a file that is not HDF5,
// not a checkpoint, of another format version, truncated, or whose arrays do
// not fit its scene is a DataError naming the file and the cause.
#pragma once

#include <cstdint>
#include <string>

#include "model/grid.hh"
#include "model/model_state.hh"

namespace granflow {

inline constexpr const char* kCheckpointFormat = "granflow-checkpoint";
inline constexpr int kCheckpointFormatVersion = 4;  // 2: strain instead of yielded (issue 11); 3: the clamp tallies, no /continuum/yielded (issue 14); 4: /continuum/fluidity and the particles' fall speed (issue 12)

/// What a checkpoint file holds.
struct Checkpoint {
  std::string scene_toml;  ///< the effective scene, as scene_to_toml() writes it (session files store the same)
  Grid grid;               ///< the grid the state lives on (a restore checks it is the scene's)
  ModelState state;
};

/// Writes `checkpoint` to `path` atomically (temp file + rename). Returns the
/// file's size in bytes. Throws OutputError (nothing is left under `path`
/// unless it existed before, in which case the old file is kept).
std::uintmax_t write_checkpoint(const std::string& path, const Checkpoint& checkpoint);

/// Reads and checks the file's structure (format, version, every dataset and
/// attribute, array lengths consistent with the stored grid). Throws DataError.
/// Whether the arrays fit the *scene* is checked when the model is restored.
Checkpoint read_checkpoint(const std::string& path);

}  // namespace granflow
