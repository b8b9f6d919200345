// Checkpoints of a run (`granflow run` and granflowd, docs/checkpoint.md):
// Checkpointer writes one every `every` tau of sim time, and restore_run()
// continues a run from one.
//
// A checkpoint is written at the first step boundary at or after each
// multiple k * every of the sim time: it never shortens a step, so a run that
// writes checkpoints takes exactly the steps of one that does not, and a run
// restored from any of them continues with the same bits.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "run/run_model.hh"
#include "model/scene.hh"

namespace granflow {

class Checkpointer {
 public:
  /// Checkpoints every `every` tau (> 0) into directory `dir` (created if
  /// missing), named checkpoint_step<step>_t<time>.h5; the first is due at
  /// the first multiple of `every` after `start_time` (the run's start: 0,
  /// or the restored checkpoint's time). Throws UsageError for every <= 0,
  /// OutputError when `dir` cannot be created.
  Checkpointer(double every, std::string dir, std::string scene_toml, double start_time);

  /// After a step: writes a checkpoint if one is due (logging its size and
  /// write time). Returns the path written, or "". Throws OutputError.
  std::string after_step(const RunModel& model);
  /// Writes one now, whatever the schedule (the end of a run). Throws OutputError.
  std::string write(const RunModel& model);

  double next_due() const { return next_due_; }  ///< sim time of the next checkpoint, tau
  long written() const { return written_; }

 private:
  double every_;
  std::string dir_, scene_toml_;
  double next_due_;
  long written_ = 0;
  std::string last_path_;
};

/// A run continued from a checkpoint.
struct RestoredRun {
  Scene scene;                      ///< the checkpoint's scene
  std::unique_ptr<RunModel> model;  ///< at the checkpoint's time, boundary state and counters
};

/// Reads checkpoint `path` and builds the model continued from it, on the
/// scene stored in it. `overrides` (--set) may only restate values: one that
/// would change a key is refused (UsageError, exit 64), since the state was
/// computed with the stored scene and a changed parameter would silently mix
/// two runs; boundary changes go through commands (or a --schedule).
/// Throws DataError (exit 65) for a bad file or a state that does not fit its scene.
RestoredRun restore_run(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace granflow
