// SessionReader: reads back a session file written by SessionWriter
// (docs/session.md): the grid, the frame times, the cumulative discharge of a
// coupled run, and one frame's fields at a time (so a long run is not held in
// memory). A file that is not a granflow session, or lacks a dataset the
// reader needs, is a DataError naming the file and what is missing.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace granflow {

/// The session's cell grid (/grid attrs).
struct SessionGrid {
  int nx = 0, ny = 0, nz = 0;  ///< cells in x, y, z
  double h = 0;                ///< spacing in x and z, d
  double hy = 0;               ///< spacing in y, d
  double origin[3] = {0, 0, 0};  ///< grid origin, d
  size_t cells() const { return static_cast<size_t>(nx) * ny * nz; }
};

/// One frame's fields, flat [nz][ny][nx] (x fastest).
struct SessionFrame {
  std::vector<float> phi;       ///< 1 per cell, packing fraction
  std::vector<float> velocity;  ///< 3 per cell: vx vy vz, sqrt(g d)
  std::vector<float> stress;    ///< 6 per cell: xx yy zz yz xz xy, Cauchy tensile positive, m g / d^2
  std::vector<float> surface;   ///< 1 per cell: level set, d, negative inside the material
  std::vector<float> solid;     ///< 1 per cell: fraction inside the pushed plate, 0..1 (0 in files without /frames/solid)
};

class SessionReader {
 public:
  /// Opens `path` read-only. Throws DataError.
  explicit SessionReader(const std::string& path);
  ~SessionReader();
  SessionReader(const SessionReader&) = delete;
  SessionReader& operator=(const SessionReader&) = delete;

  const SessionGrid& grid() const { return grid_; }
  /// Sim time of each complete frame, tau.
  const std::vector<double>& time() const { return time_; }
  /// Coupled runs: the cumulative particles out at each frame; empty otherwise.
  const std::vector<double>& discharged() const { return discharged_; }
  /// Largest continuum step between two frames, tau (0 with fewer than 2 frames):
  /// a recorded frame time may pass its nominal time by less than one step.
  double max_step() const { return max_step_; }
  /// Reads frame `index` (0 .. time().size()-1). Throws DataError.
  SessionFrame frame(size_t index) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string path_;
  SessionGrid grid_;
  std::vector<double> time_;
  std::vector<double> discharged_;
  double max_step_ = 0;
};

}  // namespace granflow
