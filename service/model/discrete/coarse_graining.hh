// Coarse graining of the deposited packing fraction along x (issue 12 item 6;
// discrete.phi_smoothing, default 1 d: no pass at h = 2.5). The cloud-in-cell
// deposition (deposition.hh) sees ~57 particles per seed cell (2.5 x 8 x
// 2.5 d): its phi carries counting noise of about 1 % from cell to cell,
// which the yield law's beta = 4 turns into friction noise and the stress into
// a patchy cell-scale pattern (the seed silo at rest: 0.90 % checkerboard
// content in p with the local rheology, 0.46 % nonlocal, 0.19 % with uniform
// phi). With the option, the continuum's phi is the deposited one convolved
// along x with a kernel of standard deviation L (d), n = round(2 L^2 / h^2)
// passes of
//   f_i <- (f_i-1 + 2 f_i + f_i+1) / 4      (variance h^2 / 2 each),
// reflected at the walls, so every pass conserves the solid in each row and
// the width in d does not depend on the grid. Only x: along z the filter
// smears the free surface. Why the default is 1 d (no pass at h = 2.5, one
// at 1.25, 3 at 0.833): docs/benchmarks.md, "Coarse graining of phi"; without
// it a grid finer than ~1 d holds cells of a few particle centres that read
// phi below phi_sep, and the initial equilibrium does not start.
#pragma once

#include <vector>

#include "model/grid.hh"

namespace granflow {

/// Passes of the [1 2 1] / 4 filter that give standard deviation `length` (d) on grid spacing h.
int coarse_graining_passes(double length, double h);

/// Smooths the cell field `solid` (Grid::cell order) along x by `passes` passes; conserves each row's sum.
void coarse_grain_along_x(const Grid& g, int passes, std::vector<double>& solid);

}  // namespace granflow
