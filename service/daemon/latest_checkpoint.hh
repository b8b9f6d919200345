// restore_latest(): where granflowd --restore-latest DIR continues after a
// restart (systemd's Restart=, docs/deploy.md): the newest checkpoint in DIR
// that reads completely. Newest is by modification time (after a RESET the
// sim time and step restart from 0, so names do not order runs); a
// checkpoint that does not read (truncated by a crash mid-write, corrupt, not
// HDF5) is logged and skipped for the next newest.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "run/checkpoints.hh"

namespace granflow {

/// The run continued from the newest complete checkpoint_*.h5 in `dir`, with
/// its path; nullopt when `dir` is missing or holds none that reads (the
/// caller starts the scene at t = 0). `overrides` as restore_run(): a --set
/// that changes a stored key is still a UsageError, not a reason to skip.
struct LatestCheckpoint {
  std::string path;
  RestoredRun run;
  std::vector<std::string> skipped;  ///< newer checkpoints that did not read, with why
};
std::optional<LatestCheckpoint> restore_latest(const std::string& dir, const std::vector<std::string>& overrides);

}  // namespace granflow
