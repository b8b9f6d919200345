// Level set of the free surface: psi at cell centres, the signed distance to
// the surface in d, negative inside the material. The surface is advected with
// the velocity (transport.hh) and reinitialised to a signed distance by fast
// marching at fixed intervals.
#pragma once

#include <vector>

#include "model/grid.hh"

namespace granflow {

/// Fraction of each cell holding material: from the level set,
/// clamp(1/2 - psi / h, 0, 1) (exact for a horizontal surface), less the part
/// of the cell inside a solid (solid_fraction, 0..1 per cell).
void fill_from_level_set(const Grid& g, const std::vector<double>& level_set,
                         const std::vector<double>& solid_fraction, std::vector<double>& fill);

/// Replaces psi by the signed distance to its zero contour, keeping the sign,
/// by first-order fast marching from the cells next to the contour (whose
/// distance is psi / |grad psi|). Periodic in y; a field without a zero
/// contour is left unchanged.
void reinitialize_level_set(const Grid& g, std::vector<double>& level_set);

}  // namespace granflow
