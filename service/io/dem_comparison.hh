// The comparison of a session's fields with a DEM reference (docs/compare.md
// has the definitions, for anyone to recompute them):
//  - map_geometry(): how the model's grid maps onto the reference cells (a
//    finer grid, h = c / n: each reference cell c x c holds n x n model cells;
//    a coarser one, h = n c: each model cell holds n x n reference cells, which
//    all take the value of that model cell; all ny layers in y), or a
//    DataError saying what differs;
//  - WindowAverage: the model's fields of one time window on the reference
//    cells: phi and the stresses plain means over the model cells and the
//    frames, the velocity phi-weighted (like the DEM's mass-weighted mean); the
//    stresses converted to the DEM's sign (compressive positive = -Cauchy);
//  - time_average(): several windows' fields to one (same weighting);
//  - compare_fields(): the velocity, phi and stress errors of two such fields;
//  - least_squares_slope(): the discharge rate of a cumulative count.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "io/dem_reference.hh"
#include "io/session_reader.hh"

namespace granflow {

/// Thresholds of the metrics (docs/compare.md).
constexpr double kMaterialPhi = 0.3;   ///< material cell: DEM phi above this
constexpr double kFlowingSpeed = 0.05; ///< flowing cell: also DEM speed above this, sqrt(g d)
constexpr double kInteriorPhi = 0.5;   ///< interior cell for phi and stress: DEM phi above this

/// How the model grid maps onto the reference cells.
/// One of model_per_ref and ref_per_model is 1.
struct GridMapping {
  int model_per_ref = 1;  ///< finer grid: model cells per reference cell along x and along z (c / h)
  int ref_per_model = 1;  ///< coarser grid: reference cells per model cell along x and along z (h / c)
  int ref_nx = 0;      ///< reference cells in x
  int ref_nz = 0;      ///< reference cells in z
  int model_nx = 0, model_ny = 0, model_nz = 0;  ///< the model grid
};

/// Checks that `grid` maps onto the cells of `dem`: origin 0, c / h or h / c an
/// integer (within 1e-6), the model's x extent equal to the reference's (the same
/// walls) and its z extent at least the reference's. Throws DataError saying what
/// differs.
GridMapping map_geometry(const SessionGrid& grid, const DemFields& dem);

/// Accumulates the model frames of one window on the reference cells. A
/// reference cell's samples are the model cells inside it (finer grid) or the
/// one model cell containing it (coarser grid), over all ny layers.
class WindowAverage {
 public:
  explicit WindowAverage(const GridMapping& mapping);
  /// Adds one frame (the session's layout, Cauchy stresses).
  void add(const SessionFrame& frame);
  /// Frames added.
  int frames() const { return frames_; }
  /// The mean fields, reference cell order iz * nx + ix; stresses compressive
  /// positive; velocity sum(phi v) / sum(phi), 0 where the model has no material.
  std::vector<DemCell> mean() const;

 private:
  GridMapping m_;
  int frames_ = 0;
  std::vector<double> phi_, phi_vx_, phi_vz_, sxx_, szz_, sxz_;  ///< sums per reference cell
  double samples_per_cell_ = 0;  ///< model cells sampled per reference cell (model_per_ref^2 * ny)
};

/// The time average of several windows' fields (all of the same grid): phi and
/// the stresses mean over the windows where finite, the velocity phi-weighted
/// over the windows where finite; NaN where no window has a finite value.
std::vector<DemCell> time_average(const std::vector<std::vector<DemCell>>& windows);

/// One error and the number of cells it is over; value NaN if no cell.
struct Metric {
  double value = std::numeric_limits<double>::quiet_NaN();
  int cells = 0;
};

/// The field errors of one comparison (docs/compare.md).
struct FieldMetrics {
  Metric velocity_material;  ///< relative L2 of (vx, vz), DEM phi > 0.3
  Metric velocity_flowing;   ///< the same, also DEM speed > 0.05
  Metric phi;                ///< mean |phi - phi_DEM|, interior cells with DEM phi > 0.5
  Metric stress;             ///< relative L2 of (sxx, szz, sxz), the same interior cells
  Metric stress_xx, stress_zz, stress_xz;  ///< relative L2 of each component
};

/// Which metrics reference cell (ix, iz) of an nx-wide grid counts in, for the
/// model value m and the reference d (docs/compare.md, "Metrics").
struct CellClass {
  bool velocity_material = false;  ///< DEM phi > 0.3, both velocities finite
  bool velocity_flowing = false;   ///< also DEM speed > 0.05
  bool phi = false;                ///< interior (not touching a side wall or the base, DEM phi > 0.5), model phi finite
  bool stress = false;             ///< interior, all six stresses finite
};
CellClass classify_cell(const DemCell& m, const DemCell& d, int ix, int iz, int nx);

/// Compares model fields with DEM fields on the same nx x nz reference cells
/// (both compressive positive). Cells with NaN in the DEM (or the model) are
/// skipped. Interior: ix 1 .. nx-2, iz >= 1.
FieldMetrics compare_fields(const std::vector<DemCell>& model, const std::vector<DemCell>& dem, int nx, int nz);

/// The two fields side by side per reference cell (cells `cell` d wide), as
/// text (docs/compare.md, "--cells"): where an error comes from.
std::string cell_table(const std::vector<DemCell>& model, const std::vector<DemCell>& reference, int nx, int nz,
                       double cell);

/// A least-squares straight-line fit of n(t) over t_from <= t <= t_to.
struct RateFit {
  double slope = std::numeric_limits<double>::quiet_NaN();  ///< per tau; NaN with fewer than 2 points
  int points = 0;                                           ///< points used
};
RateFit least_squares_slope(const std::vector<double>& t, const std::vector<double>& n, double t_from, double t_to);

}  // namespace granflow
