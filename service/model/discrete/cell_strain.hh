// Cell strain: the overlap a deformation can create between neighbouring
// particles (DESIGN.md §3 "Where the model goes next", issue 11).
//
// The continuum's displacement accumulated at the nodes since the last
// discrete step, D (sum of u dt, 3 per node), has at each cell centre the
// gradient G = dD/dx (the centred difference over the cell's 8 corner nodes,
// as the trilinear interpolation of the advection sees it; periodic in y, so
// a single y layer has no y gradient). Its symmetric part E = (G + G^T) / 2 is
// the small strain: two particles a distance d apart along n move apart by
// (n . E n) d, so no pair gets closer than
//   |E| d,   |E| = sqrt(E : E) (Frobenius, >= the largest |principal strain|).
// A rigid motion (translation, and to first order a rotation: G skew) creates
// none, however far it carries the particles. cell_strain() writes |E| per
// cell (dimensionless); the caller multiplies by the diameter.
//
// What it decides (coupled_model.hh): the discrete step is due once
// max_cell_strain() d reaches discrete.max_strain_overlap; a cell's particles
// are relaxed once the strain summed over the intervals since they were last
// relaxed exceeds discrete.relax_strain_overlap / d, together with the
// particles of the cells around it (relaxed_cells(), particles_in_cells()).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "model/grid.hh"
#include "model/discrete/particles.hh"
#include "model/worker_pool.hh"

namespace granflow {

/// |sym(grad D)| per cell (Grid::cell order) of the node field D (3 per node, d).
void cell_strain(const Grid& grid, const std::vector<double>& displacement, std::vector<double>& strain);

/// Largest |sym(grad D)| over the cells with fill > 0 (material), 0 if none.
double max_cell_strain(const Grid& grid, const std::vector<double>& displacement, const std::vector<double>& fill);

/// relax[c] = 1 for the cells with strain[c] > tolerance and the cells next to
/// them (the 3 x 3 x 3 block, periodic in y, clipped at the walls, base and top); else 0.
void relaxed_cells(const Grid& grid, const std::vector<double>& strain, double tolerance,
                   std::vector<std::uint8_t>& relax);

/// flag[p] = cell_flag of the cell holding particle p's centre (clamped into
/// the grid); returns the number flagged. On `pool` (null: the calling thread).
size_t particles_in_cells(const Grid& grid, const Particles& p, const std::vector<std::uint8_t>& cell_flag,
                          std::vector<std::uint8_t>& flag, WorkerPool* pool = nullptr);

}  // namespace granflow
