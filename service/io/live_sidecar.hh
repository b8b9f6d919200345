// LiveSidecar: the XDMF sidecar (xdmf_sidecar.hh) of a session while a
// SessionWriter writes it, built beside the writes: an XdmfSidecarBuilder fed
// each frame and particle snapshot once the session holds it, so nothing is
// read back when the session closes. Used on the writer's own thread by
// `granflow run` (SessionWriterThread) and granflowd (SessionRecorder, one per
// part).
//
// The session is the data, the sidecar a convenience: a sidecar that cannot
// be made or written never reaches the session's writes. At its first failure
// the builder is dropped (its temporaries removed), the frames after go
// nowhere, and finish() rethrows the failure.
#pragma once

#include <cstdint>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "io/session_writer.hh"
#include "io/xdmf_sidecar.hh"

namespace granflow {

/// The layout of the session SessionWriter makes for `grid` and `particles`
/// (null: a session without particles), as its sidecar needs it.
SidecarLayout session_sidecar_layout(const Grid& grid, const ParticleRecording* particles);

class LiveSidecar {
 public:
  /// Starts the sidecar of the session at `session_path` (default_xdmf_path
  /// beside it). Does not throw: a sidecar that cannot be made is a failure
  /// finish() rethrows.
  LiveSidecar(const std::string& session_path, const SidecarLayout& layout);

  /// The session's next frame, once the session holds it (its velocity and
  /// stress are taken as float32, the values the session holds).
  void add_frame(const FrameView& frame);
  /// The session's next particle snapshot at `time` (tau), once the session holds it.
  void add_snapshot(double time, const Particles& particles);

  /// Writes the XDMF text and puts the sidecar in place; says what it wrote.
  /// Rethrows the failure that dropped the builder, or throws finish's own.
  /// Once: std::logic_error after.
  XdmfSidecar finish();

 private:
  void drop();  ///< after a builder call failed: keeps why, removes its temporaries

  std::unique_ptr<XdmfSidecarBuilder> builder_;  ///< null once dropped or finished
  std::exception_ptr failure_;                   ///< why the builder was dropped
  std::vector<float> velocity_, stress_;         ///< a frame's fields as the session holds them
  bool finished_ = false;
};

}  // namespace granflow
