// SessionWriterThread: a SessionWriter (session_writer.hh) that writes on a
// thread of its own, so compressing and flushing the frames (~1.5 ms per frame
// of silo_seed's 1,680 cells) overlaps with the stepping (`granflow run`).
//
// append() copies the frame (or the particles) and queues it; the writer
// thread writes them in order, none is dropped: append() waits while
// kMaxPending are queued. The file is the one SessionWriter writes
// synchronously, byte for byte in content. A failed write stops the thread;
// the next append() or close() rethrows its exception (OutputError), so a run
// learns of it one frame later than a synchronous writer would tell it. The
// writer is then abandoned (SessionWriter::abandon): nothing more reaches the
// file, which keeps the frames of its last successful flush and, never closed,
// opens after `h5clear -s --increment` (docs/session.md). Closing it instead
// would fail again, and HDF5 1.10 crashes retrying that close at exit (a
// file-size limit made `granflow run` end in SIGSEGV instead of exit 74).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>

#include "io/live_sidecar.hh"
#include "io/owned_frame.hh"
#include "io/session_writer.hh"

namespace granflow {

class SessionWriterThread {
 public:
  /// Frames and snapshots queued and not yet written at most (memory: a few
  /// frames; what a SIGKILL can lose besides the one being written).
  static constexpr size_t kMaxPending = 4;

  /// Takes over `writer` (already created: a file that cannot be made fails
  /// in the caller's thread) and starts the writer thread. With a `sidecar`
  /// layout, the session's XDMF sidecar (default path) is built too: the thread
  /// adds every frame and snapshot it has written (live_sidecar.hh), so nothing
  /// is read back at the end; a sidecar that cannot be made is reported by
  /// finish_sidecar(), the session is written all the same.
  explicit SessionWriterThread(std::unique_ptr<SessionWriter> writer,
                               std::optional<SidecarLayout> sidecar = std::nullopt);
  /// Writes what is queued, closes the file and joins (errors are swallowed:
  /// call close() to see them).
  ~SessionWriterThread();
  SessionWriterThread(const SessionWriterThread&) = delete;
  SessionWriterThread& operator=(const SessionWriterThread&) = delete;

  /// Queues a copy of `frame` (waits while kMaxPending are queued); rethrows
  /// an earlier write's failure.
  void append(const FrameView& frame);
  /// Queues a copy of `particles` at `time` (tau), continuum `step`; as append().
  void append_particles(double time, int64_t step, const Particles& particles);
  /// Writes what is queued, closes the file, joins; rethrows a write's
  /// failure (once: a second call returns). Further appends are errors.
  void close();

  /// After close(): puts the sidecar of the frames written in place and says
  /// what it wrote; rethrows the sidecar's own failure (the session's writes
  /// go on without it). std::logic_error without a sidecar or before close().
  XdmfSidecar finish_sidecar();

  long frames_queued() const { return frames_queued_; }        ///< frames handed to append()
  long snapshots_queued() const { return snapshots_queued_; }  ///< snapshots handed to append_particles()
  bool failed() const;      ///< a write failed (the file was abandoned)
  long frames() const;      ///< frames written to the file
  long snapshots() const;   ///< snapshots written to the file
  const std::string& path() const { return writer_->path(); }

 private:
  struct Snapshot {
    double time = 0;
    int64_t step = 0;
    Particles particles;
  };
  using Item = std::variant<OwnedFrame, Snapshot>;

  void push(Item item);
  void loop();                     ///< the writer thread
  void add_to_sidecar(const Item& item);  ///< writer thread: after `item` was written
  void stop_and_join();
  void rethrow_failure();          ///< caller's thread: a failed write's exception (every call after it)

  std::unique_ptr<SessionWriter> writer_;  ///< used by the writer thread only until it is joined
  std::unique_ptr<LiveSidecar> sidecar_;   ///< likewise; null: none asked for, or finished
  long frames_queued_ = 0, snapshots_queued_ = 0;
  bool closed_ = false;

  mutable std::mutex mutex_;
  std::condition_variable changed_;  ///< an item queued or written, or stopping
  std::deque<Item> queue_;           ///< guarded by mutex_
  bool stopping_ = false;            ///< guarded by mutex_
  std::exception_ptr failure_;       ///< guarded by mutex_: the write that failed
  long frames_written_ = 0, snapshots_written_ = 0;  ///< guarded by mutex_

  std::thread thread_;  ///< last: started once the rest is constructed
};

}  // namespace granflow
