// SessionRecorder: granflowd's recording of its session to HDF5 (issue 6;
// docs/session.md, "granflowd recordings"). The step loop hands it field
// frames (at --record-hz of wall time, whether or not a DDS reader is
// matched), particle snapshots (every --record-particles-every tau of sim
// time), and a row for every command's fate, every Status and every
// BoundaryState. A writer thread makes every HDF5 call (create, append,
// flush, rollover, close), so a slow or full disk never stalls the steps.
// The handoff is bounded: a frame offered while kMaxPendingFrames are not
// yet written is dropped and counted (a snapshot waits for the next pass) (rows are small and kept,
// up to kMaxPendingRows).
//
// Crash safety: per frame the fields (and wall_time, step, counts) are
// written and flushed, then /frames/time is extended and flushed, so the
// file on disk never has a time entry whose fields are not there yet.
//
// Failures (unwritable path, disk full, file-size limit): the first failed
// HDF5 call stops the recording for good; it is logged once and reported
// in Status ("failed: reason"); nothing more is written to the file, so the
// frames before the failure stay readable. The step loop carries on.
//
// Rollover: past --record-max-mb of file size or --record-max-seconds of
// wall time, and after a reset (sim time starts again at 0), the file is
// closed and the next part opened: run.h5, run-001.h5, run-002.h5, ...,
// each a complete session file (scene, grid, the last state and status
// again, then its own frames).
//
// XDMF sidecar: each part's (run.xdmf + run.xdmf.h5, run-001.xdmf, ...) is
// built beside its writes (io/live_sidecar.hh): every frame and snapshot is
// added once flushed, so closing a part only writes the XDMF text (nothing is
// read back from the file while frames wait in the handoff). A sidecar failure
// drops that part's sidecar, logged when the part closes; the recording goes
// on. A part that failed, or was never closed (SIGKILL), gets none.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "run/run_model.hh"
#include "granflow.h"
#include "io/live_sidecar.hh"
#include "io/owned_frame.hh"
#include "io/session_writer.hh"
#include "model/grid.hh"
#include "model/discrete/particles.hh"

namespace granflow {

/// What and how often granflowd records (its --record* options).
struct RecorderOptions {
  std::string path;             ///< first part's file, e.g. run.h5
  double hz = 10;               ///< field frames per wall second
  double particles_every = 0;   ///< tau of sim time between particle snapshots; 0 = none
  double max_mb = 0;            ///< roll over once a part's file passes this many MB (1e6 bytes); 0 = no limit
  double max_seconds = 0;       ///< roll over after this many wall seconds per part; 0 = no limit
};

/// The file name of part `part` of a recording at `path`: part 0 is `path`,
/// part k > 0 inserts "-%03d" before the extension (run.h5 -> run-001.h5).
std::string recording_part_path(const std::string& path, int part);

class SessionRecorder {
 public:
  using Clock = std::chrono::steady_clock;
  /// Frames + snapshots handed over and not yet written (one being written,
  /// one waiting): what a SIGKILL can lose.
  static constexpr size_t kMaxPendingFrames = 2;
  static constexpr size_t kMaxPendingRows = 10000;

  /// Starts the writer thread; the first file is created there (a failure
  /// to create it is a recording failure, not an exception here).
  /// `particles` is given for a coupled model (the H5MD snapshot layout).
  SessionRecorder(const RecorderOptions& options, const Grid& grid, std::string scene_toml,
                  std::optional<ParticleRecording> particles, RecordingInfo info);
  /// Writes what is queued, closes the file, joins the thread.
  ~SessionRecorder();
  SessionRecorder(const SessionRecorder&) = delete;
  SessionRecorder& operator=(const SessionRecorder&) = delete;

  /// Each pass of the step loop: hands over a frame when one is due and the
  /// model has stepped since the last, and a particle snapshot when the sim
  /// time has reached the next snapshot time. `model_ok`: false after a
  /// numerical failure (nothing recorded then). A model whose time went back
  /// (a reset) starts a new part.
  void tick(const RunModel& model, bool model_ok, Clock::time_point now);
  /// When the next frame is due (the loop wakes for it).
  Clock::time_point next_frame_due() const { return next_frame_; }

  /// The fate of one command, at sim time `sim_time` (tau).
  void record_command(const granflow::BoundaryCommand& c, bool accepted, const std::string& reason, double sim_time);
  void record_status(const granflow::Status& status);
  void record_state(const granflow::BoundaryState& state);

  /// "recording PATH" (the part being written) or "failed: reason".
  std::string description() const;
  /// The file being written now ("" before the first is created).
  std::string current_path() const;
  uint64_t frames_written() const { return frames_written_; }  ///< frames flushed to disk, all parts
  uint64_t frames_dropped() const { return frames_dropped_; }  ///< frames dropped at the handoff (writer behind)
  double loop_seconds() const { return loop_seconds_; }       ///< wall seconds the step loop spent in tick()


 private:
  struct FrameItem {
    double wall = 0;    ///< s since the recording started
    OwnedFrame frame;
  };
  struct SnapshotItem {
    double time = 0;
    int64_t step = 0;
    Particles particles;
  };
  struct NewPart {};  ///< a reset: what follows goes to the next part
  using Item = std::variant<FrameItem, SnapshotItem, CommandRecord, StatusRecord, StateRecord, NewPart>;

  double wall_now() const;
  /// Queues `item` for the writer thread; false if it was dropped (full, or failed).
  bool push(Item item, bool frame);
  bool has_room() const;  ///< whether a frame or snapshot would be taken now

  // writer thread
  void loop();
  void write(Item& item);
  void write_frame(const FrameItem& f);
  bool ensure_open();                       ///< false once failed
  void next_part();
  void close_part();
  void finish_sidecar(const std::string& path, long frames);  ///< after the part at `path` closed
  void fail(const std::string& reason);
  bool failed() const;

  RecorderOptions options_;
  Grid grid_;
  std::string scene_toml_;
  std::optional<ParticleRecording> particles_;
  RecordingInfo info_;
  Clock::time_point started_ = Clock::now();

  // loop-thread bookkeeping
  Clock::duration frame_period_;
  Clock::time_point next_frame_ = started_;
  long last_step_ = -1;
  double last_time_ = -1;
  double next_snapshot_ = 0;
  long frames_handed_ = 0;       ///< frames queued for the writer (the debug log counts them)
  std::vector<double> velocity_scratch_;
  std::atomic<double> loop_seconds_{0};

  // the handoff
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Item> queue_;
  size_t pending_frames_ = 0;    ///< frames + snapshots handed over, not yet written
  bool stopping_ = false;
  std::string failure_;          ///< guarded by mutex_
  std::string current_path_;     ///< guarded by mutex_
  std::atomic<uint64_t> frames_written_{0}, frames_dropped_{0}, rows_dropped_{0};

  // writer-thread only
  std::unique_ptr<SessionWriter> writer_;
  std::unique_ptr<LiveSidecar> sidecar_;  ///< the open part's XDMF sidecar (null: no part open, or failed)
  int part_ = 0;
  bool part_pending_ = true;     ///< the next write opens a part (the first, or the one after a rollover)
  Clock::time_point part_started_;
  std::optional<StatusRecord> last_status_;
  std::optional<StateRecord> last_state_;
  bool unflushed_rows_ = false;
  double write_seconds_ = 0;     ///< wall seconds spent writing and flushing frames, and adding them to the sidecar

  std::thread thread_;  ///< last: started once the rest is constructed
};

}  // namespace granflow
