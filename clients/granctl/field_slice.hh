// FieldSlice: one quantity of a FieldFrame on the x-z plane, averaged over
// the periodic depth y, cell (i, k) centred at x = origin_x + (i + 1/2) h,
// z = origin_z + (k + 1/2) h. What `granctl watch` draws.
#pragma once

#include <cstddef>
#include <vector>

#include "granctl/granctl_options.hh"
#include "granflow.h"

namespace granflow::granctl {

/// y-mean packing fraction below which a cell counts as empty: speed and
/// pressure are not drawn there (phi is drawn everywhere but in the plate).
inline constexpr double empty_phi = 0.05;
/// y-mean fraction of a cell inside the pushed plate (FieldFrame::solid) from
/// which the cell is drawn as the solid plate, not as a value.
inline constexpr double solid_cell = 0.5;

struct FieldSlice {
  std::size_t nx = 0;  ///< cells along x
  std::size_t nz = 0;  ///< cells along z
  double h = 1;        ///< d: cell size in x and z
  double origin_x = 0, origin_z = 0;  ///< d: corner of cell (0, 0)
  std::vector<double> values;         ///< [nz][nx], x fastest; NaN = empty cell or the plate
  /// [nz][nx] y-mean fraction of the cell inside the pushed plate, 0..1 (0 when the frame has none).
  std::vector<double> solid;

  double at(std::size_t i, std::size_t k) const { return values[k * nx + i]; }
  bool is_solid(std::size_t i, std::size_t k) const { return !solid.empty() && solid[k * nx + i] >= solid_cell; }
};

/// The y-averaged x-z slice of `field` in `frame`: phi; speed = |velocity|
/// (sqrt(g d)); pressure = -(sxx + syy + szz)/3 (m g/d^2, compression positive);
/// NaN in the plate's cells (is_solid). A frame without solid (a publisher of
/// the older contract) has no plate cells. Throws DataError if the frame's arrays do not match nx ny nz.
FieldSlice slice_of(const granflow::FieldFrame& frame, WatchField field);

}  // namespace granflow::granctl
