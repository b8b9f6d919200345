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
/// pressure are not drawn there (phi is drawn everywhere).
inline constexpr double empty_phi = 0.05;

struct FieldSlice {
  std::size_t nx = 0;  ///< cells along x
  std::size_t nz = 0;  ///< cells along z
  double h = 1;        ///< d: cell size in x and z
  double origin_x = 0, origin_z = 0;  ///< d: corner of cell (0, 0)
  std::vector<double> values;         ///< [nz][nx], x fastest; NaN = empty cell

  double at(std::size_t i, std::size_t k) const { return values[k * nx + i]; }
};

/// The y-averaged x-z slice of `field` in `frame`: phi; speed = |velocity|
/// (sqrt(g d)); pressure = -(sxx + syy + szz)/3 (m g/d^2, compression positive).
/// Throws DataError if the frame's arrays do not match nx ny nz.
FieldSlice slice_of(const granflow::FieldFrame& frame, WatchField field);

}  // namespace granflow::granctl
