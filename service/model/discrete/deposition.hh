// Deposition: step 3 of the discrete step (DESIGN.md §3 "Discrete"), and the
// particle-grid interpolation step 1 (advection) needs.
//
// deposit_volume_fraction: each particle's volume V_p = pi d^3 / 6 is spread
// over the 2 x 2 x 2 cell centres around it with cloud-in-cell (trilinear)
// weights, a kernel one cell wide:
//   w_i(x) = 1 - |x / h - 1/2 - i| for the two cell centres bracketing x (same in y, z),
//   phi_c = sum_p V_p w_i w_j w_k / (h hy h).
// In y the cells wrap (periodic). In x and z a weight that would fall on a
// centre outside the grid (beyond a wall, below the base, above the top) is
// folded back onto the boundary cell it came through, so each particle's
// weights still sum to 1 and
//   sum_c phi_c V_cell = sum_p V_p
// holds to rounding wherever the particles are (also on faces, at walls, or
// outside the grid: a particle below the base or above the top is counted in
// the boundary cells; the caller removes discharged particles first).
//
// interpolate_nodes: a vector field given at the Wilkins nodes (x = i h,
// y = j hy periodic, z = k h; 3 values per node, index 3 Grid::node(i,j,k) + c)
// is interpolated trilinearly to each particle centre, so a field linear in x
// and z (and in y away from the periodic seam) is reproduced exactly. Outside
// the node range in x or z the nearest boundary values are used (no
// extrapolation).
//
// interpolate_cells: a scalar cell field (one value per cell, Grid::cell()) at
// one point, trilinear between the cell centres around it with the deposit's
// cloud-in-cell weights (the adjoint of depositing a point there), so beyond
// the outermost centres in x or z it takes the nearest one's value.
#pragma once

#include <vector>

#include "model/grid.hh"
#include "model/discrete/particles.hh"
#include "model/worker_pool.hh"

namespace granflow {

/// Solid volume fraction per cell (deposited particle volume / cell volume),
/// resized to grid.cells() and indexed by Grid::cell(). On `pool` (null: the
/// calling thread) by bands of cell rows, each visiting only the particles
/// that reach its rows; every cell adds its particles in index order, so the
/// bits do not depend on the thread count.
void deposit_volume_fraction(const Grid& grid, const Particles& p, std::vector<double>& phi,
                             WorkerPool* pool = nullptr);

/// Per-particle vector, structure of arrays (index = particle).
struct ParticleVectors {
  std::vector<double> x, y, z;  ///< components, units of the interpolated field
  void resize(size_t n) { x.resize(n), y.resize(n), z.resize(n); }
};

/// Trilinear interpolation of the node field `node_values` (3 per node, size
/// 3 grid.nodes()) at every particle centre, into out (resized to p.size()).
/// Used to advect particles by the continuum displacement accumulated at the
/// nodes over a discrete interval (sum of u dt, d). On `pool` (null: the
/// calling thread) by blocks of particles, each its own output.
void interpolate_nodes(const Grid& grid, const std::vector<double>& node_values, const Particles& p,
                       ParticleVectors& out, WorkerPool* pool = nullptr);

/// The cell field `cell_values` (size grid.cells()) at the point (x, y, z), d:
/// e.g. the level set's height above the free surface at a particle centre.
double interpolate_cells(const Grid& grid, const std::vector<double>& cell_values, double x, double y, double z);

}  // namespace granflow
