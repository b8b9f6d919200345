// XDMF sidecar of a session file, so ParaView opens a recorded session in one
// step (docs/session.md, "Opening in ParaView").
//
// Two files are written beside each other (SESSION.xdmf and SESSION.xdmf.h5 by
// default, next to SESSION.h5); the session file itself is only read (it may
// be a live or just-closed recording):
//   SESSION.xdmf     XDMF 3 text: a temporal collection of 3DCoRectMesh grids,
//                    one per frame (Time = /frames/time), with cell attributes
//                    phi, speed, velocity (Vector), pressure, stress (Tensor6),
//                    surface, solid (when the session has /frames/solid); and, when the session has /particles, a temporal
//                    collection of Polyvertex grids, one per snapshot with
//                    particles, with node attributes id and diameter.
//   SESSION.xdmf.h5  HDF5 companion: per frame, HDF5 virtual datasets mapping
//                    the session's frame slice of phi, velocity, surface, solid and
//                    stress (reordered to XDMF's Tensor6 order xx xy xz yy yz
//                    zz) without copying them, and the derived speed |v|
//                    (sqrt(g d)) and pressure -(sxx+syy+szz)/3 (m g/d^2) as
//                    real data; per snapshot, virtual datasets of the rows
//                    present (so no reader meets the NaN rows).
// Each XDMF item is then a plain dataset: the XDMF readers of ParaView 5.11
// (XDMF Reader, Xdmf3 Reader S/T) all read it, while hyperslabs and functions
// inside XDMF are read inconsistently by them.
//
// Both files are written atomically: a temporary file in the target directory,
// fsync, rename (the companion first, so an XDMF file never names a partial one).
// write_xdmf_sidecar() makes them from a finished session; XdmfSidecarBuilder
// the same files frame by frame while the session is written.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace granflow {

/// What write_xdmf_sidecar wrote.
struct XdmfSidecar {
  std::string xdmf_path;       ///< the XDMF file
  std::string companion_path;  ///< the HDF5 companion it reads
  long frames = 0;             ///< field frames (grids of the temporal collection)
  long snapshots = 0;          ///< particle snapshots listed (those with particles)
  std::uintmax_t bytes = 0;    ///< size of both files together, bytes
};

/// The default sidecar of a session: SESSION.h5 -> SESSION.xdmf (same directory).
std::string default_xdmf_path(const std::string& h5_path);

/// What a sidecar needs of a session before its first frame.
struct SidecarLayout {
  int nx = 0, ny = 0, nz = 0;    ///< cells
  double h = 0, hy = 0;          ///< spacing in x and z, in y, d
  double origin[3] = {0, 0, 0};  ///< x, y, z, d
  bool solid = true;             ///< the session has /frames/solid (files before it was added do not)
  int64_t particle_rows = 0;     ///< rows per particle snapshot (Nmax); 0: no /particles
};

/// Builds the sidecar of the session at `h5_path` frame by frame, from the
/// frames' velocity and stress as the session holds them (float32), so that a
/// session being written needs nothing read back at its end (SessionWriterThread
/// builds it beside the writes). The files are write_xdmf_sidecar()'s.
/// Add frame k only once the session holds it. Throws as write_xdmf_sidecar().
class XdmfSidecarBuilder {
 public:
  /// Creates the companion's temporary; `xdmf_path` empty: default_xdmf_path.
  XdmfSidecarBuilder(const std::string& h5_path, const SidecarLayout& layout, const std::string& xdmf_path = "");
  /// An unfinished sidecar leaves nothing behind (its temporaries are removed).
  ~XdmfSidecarBuilder();
  XdmfSidecarBuilder(const XdmfSidecarBuilder&) = delete;
  XdmfSidecarBuilder& operator=(const XdmfSidecarBuilder&) = delete;

  /// The session's next frame, at `time` (tau): 3 and 6 values per cell.
  void add_frame(double time, std::span<const float> velocity, std::span<const float> stress);
  /// The session's next particle snapshot, at `time` (tau), with `present` rows.
  void add_snapshot(double time, int64_t present);
  long frames() const;  ///< frames added
  /// Writes the XDMF text and puts both files in place (temporary, fsync, rename).
  XdmfSidecar finish();

 private:
  struct Impl;
  /// The companion's file and, for a session with particles, its vertex numbers.
  static void create_companion(Impl& m);
  std::unique_ptr<Impl> impl_;
};

/// Reads the session `h5_path` (layout docs/session.md, format_version 1 or 2)
/// and writes its sidecar to `xdmf_path` (default_xdmf_path if empty) and the
/// companion beside it (xdmf_path + ".h5"). Throws DataError if `h5_path` is not
/// a readable granflow session (not HDF5, truncated, missing datasets, no
/// frames), OutputError if the sidecar cannot be written.
XdmfSidecar write_xdmf_sidecar(const std::string& h5_path, const std::string& xdmf_path = "");

}  // namespace granflow
