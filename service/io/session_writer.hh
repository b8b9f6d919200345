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
//
// Every series has an unlimited first dimension. Field series are chunked one
// frame per chunk and deflate-compressed (with shuffle); time and step in chunks
// of 1024 frames. append() writes the fields first and time/step last, then
// flushes the file, so a writer killed at any moment leaves a readable file whose
// /frames/time length counts the complete frames.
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
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "model/grid.hh"
#include "model/particles.hh"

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

class SessionWriter {
 public:
  /// Creates (or truncates) `path` and writes /scene and /grid and the empty
  /// series. Throws OutputError naming the path and the HDF5 cause.
  /// With `particles`, the coupled-run series and the H5MD particle groups too.
  SessionWriter(const std::string& path, const Grid& grid, const std::string& scene_toml,
                const ParticleRecording* particles = nullptr);
  /// Closes the file (errors at this point are swallowed; call close() to see them).
  ~SessionWriter();
  SessionWriter(const SessionWriter&) = delete;
  SessionWriter& operator=(const SessionWriter&) = delete;

  /// Appends one frame and flushes the file. The spans must have cells() (phi,
  /// surface), 3 cells() (velocity) and 6 cells() (stress) values; throws
  /// std::logic_error if not, OutputError on an HDF5 failure.
  void append(const FrameView& frame);

  /// Appends one particle snapshot at `time` (tau) and continuum `step`, and
  /// flushes. Only for a session made with a ParticleRecording, and at most
  /// max_particles particles (std::logic_error otherwise); OutputError on HDF5 failure.
  void append_particles(double time, int64_t step, const Particles& particles);

  /// Flushes and closes the file; further append() calls are errors. Idempotent.
  void close();

  long frames() const;              ///< frames appended so far
  long snapshots() const;           ///< particle snapshots appended so far
  const std::string& path() const;  ///< the session file

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace granflow
