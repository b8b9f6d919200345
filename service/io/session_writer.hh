// SessionWriter: records one run to an HDF5 session file (DESIGN.md §5), frame
// by frame. Layout (docs/session.md), which later tools rely on:
//
//   /              attrs format = "granflow-session", format_version = 1
//   /scene         group, attr toml: the effective scene (scene_to_toml), string
//   /grid          group, attrs nx, ny, nz (int, cells), h, hy (double, d),
//                  origin (3 doubles, d; 0, 0, 0)
//   /frames/time      [T]                  float64, tau
//   /frames/step      [T]                  int64, continuum steps since t = 0
//   /frames/phi       [T][nz][ny][nx]      float32, packing fraction
//   /frames/velocity  [T][nz][ny][nx][3]   float32, vx vy vz at cell centres, sqrt(g d)
//   /frames/stress    [T][nz][ny][nx][6]   float32, xx yy zz yz xz xy, Cauchy,
//                                          tensile positive, m g / d^2
//   /frames/surface   [T][nz][ny][nx]      float32, level set, d, negative inside
//   /frames/solid     [T][nz][ny][nx]      float32, fraction of the cell inside the
//                                          pushed plate, 0..1 (absent in files written
//                                          before it was added: read as 0)
//
// Every series has an unlimited first dimension. Field series are chunked one
// frame per chunk and deflate-compressed (with shuffle); time and step in chunks
// of 1024 frames. append() writes the fields first and time/step last, then
// flushes the file, so a writer killed at any moment leaves a readable file whose
// /frames/time length counts the complete frames. With GRANFLOW_WRITE_JOURNAL
// set, each frame and snapshot write is journalled before and after
// (io/write_journal.hh), for the kill tests.
//
// Coupled runs (a ParticleRecording given) add, per frame,
//   /frames/discharged   [T]  int64, cumulative count out through the orifice
//   /frames/particles_in [T]  int64, count in the container
// and particle snapshots in H5MD 1.1 layout (append_particles()):
//   /h5md                       attr version = [1, 1]; groups author (attr name),
//                               creator (attrs name, version)
//   /particles/all/box          attrs dimension = 3, boundary = [none, periodic, none];
//                               dataset edges [3] (width, depth, height), d
//   /particles/all/position/value [S][Nmax][3] float32, d, NaN rows absent
//   /particles/all/id/value       [S][Nmax]    int64, -1 absent
//   /particles/all/diameter/value [S][Nmax]    float32, d, NaN absent
//   /particles/all/<element>/step [S] int64, time [S] float64 (tau): one pair,
//                               hard-linked into the three elements
// Nmax = the initial count; the particles present fill rows 0..n-1 (storage
// order, follow a particle by its id). Values are chunked one snapshot per
// chunk and compressed; step and time are written last, then the file is
// flushed, so the length of .../position/time counts the complete snapshots.
//
// A granflowd recording (a RecordingInfo given) is format_version 2 (docs/session.md,
// "Recordings"): root attrs writer, unit, bead_diameter, part, previous;
// /frames/wall_time [T] float64 s (written with the fields, before time); the
// compound tables /commands, /status, /state (CommandRecord, StatusRecord,
// StateRecord). The file is created with the 1.10 format, every object is made
// first, then SWMR write mode starts (H5Fstart_swmr_write), so a reader opened
// with H5F_ACC_SWMR_READ follows it while it grows.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <string>

#include "model/grid.hh"
#include "model/discrete/particles.hh"

namespace granflow {

/// One frame's fields at cell centres, flat with x fastest, then y, then z
/// (i.e. [nz][ny][nx] C order), as ContinuumSolver gives them.
struct FrameView {
  double time = 0;                   ///< sim time, tau
  int64_t step = 0;                  ///< continuum steps taken since t = 0
  std::span<const double> phi;       ///< 1 per cell, packing fraction
  std::span<const double> velocity;  ///< 3 per cell (vx, vy, vz), sqrt(g d)
  std::span<const double> stress;    ///< 6 per cell (xx yy zz yz xz xy), m g / d^2
  std::span<const double> surface;   ///< 1 per cell, level set, d
  std::span<const double> solid;     ///< 1 per cell, fraction inside the pushed plate, 0..1 (1: no material); empty = 0
  int64_t discharged = 0;            ///< coupled runs: cumulative particles out through the orifice
  int64_t particles_in = 0;          ///< coupled runs: particles in the container
};

/// What a coupled run's session records of its particles.
struct ParticleRecording {
  int64_t max_particles = 0;   ///< Nmax: rows per snapshot (the initial count)
  double box[3] = {0, 0, 0};   ///< container width, depth (periodic), height, d
  std::string author = "unknown";   ///< /h5md/author name
  std::string creator_version = ""; ///< /h5md/creator version (granflow's)
};

/// What makes a session a granflowd recording (format_version 2, SWMR).
struct RecordingInfo {
  std::string writer = "granflowd";  ///< root attr writer
  std::string unit;                  ///< root attr unit: the silo's name
  double bead_diameter = 0;          ///< root attr bead_diameter, m
  int part = 0;                      ///< root attr part: 0 for the first file, then 1, 2, ...
  std::string previous;              ///< root attr previous: file name of the part before, "" for the first
};

/// Fixed-length text fields of the recorded tables: NUL-padded, cut to fit.
template <size_t N>
struct FixedText {
  char text[N] = {};
  void set(const std::string& s) {
    std::fill(text, text + N, '\0');
    s.copy(text, std::min(s.size(), N - 1));  // keeps a NUL at the end
  }
  std::string str() const { return std::string(text, strnlen(text, N)); }
};

/// One row of /commands: a BoundaryCommand the daemon received and its fate.
struct CommandRecord {
  double wall_time = 0;        ///< s since the recording started
  double sim_time = 0;         ///< tau: when it was applied (or rejected)
  FixedText<64> source;
  uint64_t seq = 0;
  int32_t kind = 0;            ///< granflow::CommandKind value
  double push_speed = 0;       ///< sqrt(g d)
  double orifice_width = 0;    ///< d
  uint8_t accepted = 0;        ///< 1 accepted, 0 rejected
  FixedText<128> reason;       ///< why it was rejected; "" when accepted
};

/// One row of /status: a Status the daemon published (without the phase seconds).
struct StatusRecord {
  double wall_time = 0;        ///< s since the recording started
  double sim_time = 0;         ///< tau
  double real_time_factor = 0;
  double tau_per_wall_second = 0;
  double requested_pace = 0;
  uint64_t continuum_steps = 0, discrete_steps = 0, particles = 0, discharged = 0;
  double discharge_rate = 0;   ///< particles per tau
  uint64_t field_frames = 0, field_frames_skipped = 0;
  FixedText<16> health;
  FixedText<128> health_message;
};

/// One row of /state: a BoundaryState the daemon published.
struct StateRecord {
  double wall_time = 0;        ///< s since the recording started
  double sim_time = 0;         ///< tau
  uint8_t orifice_open = 0;
  double orifice_width = 0;    ///< d
  double push_speed = 0;       ///< sqrt(g d)
  double plate_height = 0;     ///< d
  uint8_t has_plate = 0, paused = 0;
  FixedText<64> last_accepted_source;
  uint64_t last_accepted_seq = 0;
  FixedText<64> last_rejected_source;
  uint64_t last_rejected_seq = 0;
  FixedText<128> last_rejected_reason;
};

class SessionWriter {
 public:
  /// Creates (or truncates) `path` and writes /scene and /grid and the empty
  /// series. Throws OutputError naming the path and the HDF5 cause.
  /// With `particles`, the coupled-run series and the H5MD particle groups too.
  /// With `recording`, a granflowd recording (format 2, the tables, SWMR write mode).
  SessionWriter(const std::string& path, const Grid& grid, const std::string& scene_toml,
                const ParticleRecording* particles = nullptr, const RecordingInfo* recording = nullptr);
  /// Closes the file (errors at this point are swallowed; call close() to see them).
  ~SessionWriter();
  SessionWriter(const SessionWriter&) = delete;
  SessionWriter& operator=(const SessionWriter&) = delete;

  /// Appends one frame and flushes the file. The spans must have cells() (phi,
  /// surface; solid, or none for 0 everywhere), 3 cells() (velocity) and 6
  /// cells() (stress) values; throws
  /// std::logic_error if not, OutputError on an HDF5 failure.
  void append(const FrameView& frame);
  /// A recording's append: the frame and its wall time (s since the recording
  /// started) in /frames/wall_time. Only for a session made with a RecordingInfo.
  void append(const FrameView& frame, double wall_time);

  /// Appends one row to /commands, /status or /state (recordings only; std::logic_error
  /// otherwise). Not flushed: flush() after a batch (append() flushes too).
  void append(const CommandRecord& row);
  void append(const StatusRecord& row);
  void append(const StateRecord& row);
  /// Flushes the file (OutputError on failure).
  void flush();

  /// Appends one particle snapshot at `time` (tau) and continuum `step`, and
  /// flushes. Only for a session made with a ParticleRecording, and at most
  /// max_particles particles (std::logic_error otherwise); OutputError on HDF5 failure.
  void append_particles(double time, int64_t step, const Particles& particles);

  /// Flushes and closes the file; further append() calls are errors. Idempotent.
  void close();

  /// After a failed write: cuts the file off without writing anything more to
  /// it (io/hdf5_abandon.hh): the file descriptor HDF5 holds now points to
  /// /dev/null, so neither the close nor anything HDF5 still had to write can
  /// overwrite what is on disk (the file keeps the state of its last
  /// successful flush). Further calls are errors; close() then does nothing.
  void abandon();

  long frames() const;              ///< frames appended so far
  long snapshots() const;           ///< particle snapshots appended so far
  long rows(const char* table) const;  ///< rows appended to "commands", "status" or "state"
  const std::string& path() const;  ///< the session file

 private:
  void append_frame_with(const FrameView& frame, const double* wall_time);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace granflow
