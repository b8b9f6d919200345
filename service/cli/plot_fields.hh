// The fields `granflow plot` draws (docs/cli.md, "granflow plot"): one value
// (or one in-plane stress tensor) per cell of an x-z slice, from a session
// frame (averaged over the y layers) or from a DEM reference window.
//
//   phi               packing fraction
//   speed             |u| of the cell-centre velocity, sqrt(g d)
//   pressure          model: p = -tr(sigma)/3; DEM: (s_xx + s_zz)/2 (the DEM
//                     file has no s_yy), m g/d^2
//   shear_rate        sqrt(2 D':D'), D the symmetric in-plane velocity
//                     gradient by centred differences between neighbouring
//                     material cells (one-sided at the edge of the material),
//                     D' its deviatoric part (plane strain, D_yy = 0), 1/tau
//   principal_stress  the in-plane stress (s_xx, s_zz, s_xz), compressive positive
//
// Cells without material are NaN (blank in the picture): model cells whose
// centre is outside the material (level set >= 0) in every y layer; DEM cells
// with phi below 0.1 or nan. Model cells mostly inside the pushed plate
// (y-mean /frames/solid >= 0.5) are NaN too and marked solid (drawn grey).
#pragma once

#include <string>
#include <vector>

#include "io/dem_reference.hh"
#include "io/session_reader.hh"

namespace granflow {

enum class PlotField { phi, speed, pressure, shear_rate, principal_stress };

/// Parses a field name (phi, speed, ...). Throws UsageError naming the choices.
PlotField parse_plot_field(const std::string& name);
std::string plot_field_name(PlotField field);
/// Unit of the field's values, for the colour bar ("" for phi).
std::string plot_field_unit(PlotField field);

/// One x-z slice on a square cell grid, x fastest, k = 0 the bottom row.
struct Slice {
  int nx = 0, nz = 0;
  double cell = 0;            ///< cell size in x and z, d
  std::vector<double> value;  ///< the field per cell; NaN where there is no material
  /// principal_stress only: in-plane stress per cell, compressive positive,
  /// m g/d^2: s_xx, s_zz, s_xz (NaN where there is no material).
  std::vector<double> sxx, szz, sxz;
  /// Model slices: 1 where the cell is mostly inside the pushed plate (value NaN); empty for DEM slices.
  std::vector<char> solid;
  double width() const { return nx * cell; }   ///< d
  double height() const { return nz * cell; }  ///< d
};

/// The model's slice: frame fields averaged over the y layers holding material
/// at the cell (surface < 0). `surface` is the frame's level set.
Slice model_slice(const SessionGrid& grid, const SessionFrame& frame, PlotField field);
/// The DEM window's slice (compressive positive stresses, as in the file).
Slice dem_slice(const DemFields& fields, const DemWindow& window, PlotField field);

/// In-plane principal stresses of a compressive-positive (s_xx, s_zz, s_xz):
/// major >= minor, and the angle of the major direction from the x axis, rad.
struct PrincipalStress {
  double major = 0, minor = 0, angle = 0;
};
PrincipalStress principal_stress(double sxx, double szz, double sxz);

}  // namespace granflow
