// Transport of cell fields by the continuum velocity (Eulerian grid):
//   level set and stress:  dq/dt + u.grad q = 0, first-order upwind;
//   packing fraction:      dphi/dt + div(phi u) = 0, conservative upwind fluxes
// through the cell faces (face velocity = mean of the face's 4 nodes).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "model/clamp_tally.hh"
#include "model/grid.hh"
#include "model/worker_pool.hh"

namespace granflow {

/// Cells (or nodes) per block of the continuum's threaded loops, about: blocks
/// of whole rows, a function of the grid only. Even, so that a pair of cells
/// worked together (double_pair.hh) stays in one block.
inline constexpr size_t kCellBlock = 256;

/// Velocity at every cell centre, from the node velocities (3 per cell).
std::vector<double> cell_velocities(const Grid& g, const std::vector<double>& node_velocity);
/// The same into `out` (resized to 3 per cell), cell rows in blocks on `pool`
/// (null: this thread; the same bits either way).
void cell_velocities(const Grid& g, const std::vector<double>& node_velocity, std::vector<double>& out,
                     WorkerPool* pool = nullptr);

/// Upwind advection of a cell field with `components` values per cell over dt,
/// using the old field for the differences: on return `old` (the caller's
/// scratch, swapped with `field`) holds the field before the step. Only cells
/// where active[c] != 0 change (every cell when `active` is null); a neighbour
/// that is outside the grid or not active counts as equal to the cell (no
/// gradient across it). Cell rows in blocks on `pool` (null: this thread; the
/// same bits either way).
void advect_upwind(const Grid& g, const std::vector<double>& cell_velocity, double dt, int components,
                   std::vector<double>& field, const std::vector<char>* active, std::vector<double>& old,
                   WorkerPool* pool = nullptr);

/// What advect_phi needs besides the velocity: per cell, before and after
/// this step's level-set advection and plate move.
struct PhiTransportInput {
  const std::vector<double>& level_set;     ///< before the step, d
  const std::vector<double>& fill_before;   ///< material fraction of each cell before
  const std::vector<double>& fill_after;    ///< and after
  const std::vector<double>& plate_before;  ///< fraction of each cell inside the plate before
  const std::vector<double>& plate_after;   ///< and after
  double dt;                                ///< tau
  double phi_max;                           ///< densest packing a cell may hold
  std::function<double(int)> orifice_open;  ///< open part of the base face under column i
};

/// What one advect_phi call moved out through the base and what its bounds
/// changed (clamp_tally.hh), solid volume, d^3.
struct PhiTransportResult {
  double discharged = 0;
  PhiClampTally clamps;
};

/// Conservative transport of the solid volume phi * fill * V over dt, then
/// phi = solid / (fill_after V): mass moves only across faces and out of the
/// orifice, whatever the level set does. A face carries u A dt times the
/// upwind phi and its wetted part (the fill formula at the face, so nothing
/// crosses the free surface into empty cells); faces of cells wholly inside the
/// plate carry nothing, and where the plate squeezes a cell faster than the
/// fluxes empty it the excess moves to the cell above. Side-wall faces carry
/// no flux (zero normal velocity); base faces only outward through the open
/// slot; the top lets material out. Returns the solid volume that left through
/// the base, d^3 (mass = rho_s times it), and what the bounds removed or added:
/// excess above phi_max in the top row, solid left in a cell whose fill went
/// to 0, and the floor at 0.
/// `scratch` holds the per-cell work arrays between calls (no allocation per step).
struct PhiTransportScratch {
  std::vector<double> old, outflow, solid;  ///< phi before, net outflow (d^3), solid after (units of V)
  std::vector<double> face_flux;            ///< plane grid: flux out of each cell's +x and +z faces, 2 per cell, d^3
};
PhiTransportResult advect_phi(const Grid& g, const std::vector<double>& node_velocity, const PhiTransportInput& input,
                              std::vector<double>& phi, PhiTransportScratch& scratch);

}  // namespace granflow
