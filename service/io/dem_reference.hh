// DEM reference files (../shared/reference/dem/README.md, LAMMPS): the
// coarse-grained fields of a silo draining through a slot, and its discharge.
//
// Fields file (fields_W40_D6.txt): one cell of one time window a line,
//   t_window_start ix iz x_center z_center phi vx vz sxx szz sxz
// '#' starts a comment; `nan` marks an empty cell (vx, vz; also allowed in phi
// and the stresses). Cells are square in x-z (size c = 2.5 d in the reference,
// the whole periodic depth in y): x_center = (ix + 1/2) c, z_center = (iz + 1/2) c.
// Windows average (t_window_start, t_window_start + window_length]. Stresses
// are COMPRESSIVE positive (minus the Cauchy stress), m g / d^2.
//
// Discharge file (discharge_W40_D6.txt): `t N_out N_in_box rate` a line (rate
// may be `nan`), t in tau, N_out the cumulative count out.
//
// Any problem (wrong column count, a non-number, a cell centre that does not
// match its index, a cell given twice, a window with cells missing, unequal
// window spacing, time going backwards) is a DataError "file:line: ...".
#pragma once

#include <istream>
#include <string>
#include <vector>

namespace granflow {

/// One reference cell of one window; NaN where the file says nan.
struct DemCell {
  double phi = 0;  ///< packing fraction
  double vx = 0;   ///< mass-weighted mean x velocity, sqrt(g d)
  double vz = 0;   ///< mass-weighted mean z velocity, sqrt(g d)
  double sxx = 0;  ///< contact stress xx, compressive positive, m g / d^2
  double szz = 0;  ///< contact stress zz, compressive positive, m g / d^2
  double sxz = 0;  ///< contact stress xz, compressive positive, m g / d^2
};

/// One time window: the cells in order iz * nx + ix.
struct DemWindow {
  double t_start = 0;          ///< the window is (t_start, t_start + window_length], tau
  std::vector<DemCell> cells;  ///< nx * nz cells, x fastest
};

/// The coarse-grained fields: every window on the same nx x nz grid.
struct DemFields {
  int nx = 0;                       ///< cells in x (ix = 0 .. nx-1)
  int nz = 0;                       ///< cells in z (iz = 0 .. nz-1)
  double cell = 0;                  ///< cell size in x and z, d (2.5 in the reference)
  double window_length = 2.0;       ///< window duration, tau: the spacing of t_start (2 if one window)
  std::vector<DemWindow> windows;   ///< by increasing t_start
};

/// The cumulative discharge count.
struct DemDischarge {
  std::vector<double> time;   ///< t, tau, increasing
  std::vector<double> n_out;  ///< cumulative particles out at t
};

/// Reads a fields file. Throws DataError (unreadable or malformed).
DemFields read_dem_fields(const std::string& path);
/// As read_dem_fields, from a stream; `source` names it in messages.
DemFields parse_dem_fields(std::istream& in, const std::string& source);

/// Reads a discharge file. Throws DataError (unreadable or malformed).
DemDischarge read_dem_discharge(const std::string& path);
/// As read_dem_discharge, from a stream; `source` names it in messages.
DemDischarge parse_dem_discharge(std::istream& in, const std::string& source);

}  // namespace granflow
