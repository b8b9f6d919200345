// Transport of cell fields by the continuum velocity (Eulerian grid):
//   level set and stress:  dq/dt + u.grad q = 0, first-order upwind;
//   packing fraction:      dphi/dt + div(phi u) = 0, conservative upwind fluxes
// through the cell faces (face velocity = mean of the face's 4 nodes).
#pragma once

#include <Eigen/Core>
#include <functional>
#include <vector>

#include "grid.hh"

namespace granflow {

/// Velocity at every cell centre, from the node velocities (3 per cell).
std::vector<double> cell_velocities(const Grid& g, const std::vector<double>& node_velocity);

/// Upwind advection of a cell field with `components` values per cell over dt,
/// using the old field for the differences. Only cells where active(c) is true
/// change; a neighbour that is outside the grid or not active counts as equal
/// to the cell (no gradient across it).
void advect_upwind(const Grid& g, const std::vector<double>& cell_velocity, double dt, int components,
                   std::vector<double>& field, const std::function<bool(size_t)>& active);

/// Conservative upwind transport of phi over dt. Faces on the side walls carry
/// no flux (their nodes have zero normal velocity); base faces carry flux only
/// outward, weighted by open_fraction(i) of the face under column i; the top
/// face lets material out. Returns the volume of solid that left through the
/// base, d^3 (sum of phi fill |u_z| area dt), so mass = rho_s * that.
double advect_phi(const Grid& g, const std::vector<double>& node_velocity, const std::vector<double>& fill,
                  double dt, const std::function<double(int)>& open_fraction, std::vector<double>& phi);

}  // namespace granflow
