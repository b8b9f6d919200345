// Small scenes for the physics tests, built in code so each test states the
// parameters it depends on.
#pragma once

#include <cmath>
#include <vector>

#include "model/continuum/continuum_solver.hh"
#include "model/continuum/discrete_operators.hh"
#include "model/grid.hh"
#include "model/scene.hh"

namespace granflow::test {

/// A closed column of width W and fill H (container height 1.5 H), frictionless
/// walls and base unless mu is given, spacing h, phi 0.6, orifice closed.
inline Scene column(double width, double fill, double h, double wall_mu = 0.0) {
  Scene s;
  s.name = "test_column";
  s.container.width = width;
  s.container.depth = h;
  s.container.height = 1.5 * fill;
  s.grid.h = h;
  s.material.fill_height = fill;
  s.material.phi = 0.6;
  s.walls.mu = wall_mu;
  s.walls.base_mu = wall_mu;
  s.orifice.center = 0.5 * width;
  s.orifice.width = 0.1 * width;
  s.orifice.open = false;
  return s;
}

/// A full box without gravity and with an elastic-only material (mu_y = 2):
/// a patch for driving the stress update kinematically.
inline Scene patch(int cells_x, int cells_z, double h, int y_layers = 1) {
  Scene s;
  s.name = "test_patch";
  s.container.width = cells_x * h;
  s.container.depth = y_layers * h;
  s.container.height = cells_z * h;
  s.grid.h = h;
  s.grid.y_layers = y_layers;
  s.material.fill_height = cells_z * h + 10 * h;  // full, surface far above
  s.physics.gravity = 0.0;
  s.yield.mu_0 = s.yield.mu_min = s.yield.mu_max = 2.0;
  s.orifice.center = 0.5 * s.container.width;
  s.orifice.width = h;
  s.numerics.hourglass = 0.0;
  return s;
}

/// Sets every cell's stress to sigma.
inline void set_uniform_stress(ContinuumSolver& solver, const Eigen::Matrix3d& sigma) {
  for (size_t c = 0; c < solver.grid().cells(); ++c) store_stress(solver.state().stress, c, sigma);
}

/// Sets every node's velocity to field(x, y, z).
template <class Field>
void set_node_velocity(ContinuumSolver& solver, Field field) {
  const Grid& g = solver.grid();
  for (int k = 0; k <= g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i <= g.nx; ++i) {
        const Eigen::Vector3d u = field(g.node_x(i), j * g.hy, g.node_z(k));
        const size_t n = g.node(i, j, k);
        for (int q = 0; q < 3; ++q) solver.state().velocity[3 * n + q] = u[q];
      }
}

/// Basal sigma_zz averaged across the width: each column's bottom two cell
/// centres extrapolated linearly to z = 0.
inline double basal_szz(const ContinuumSolver& solver) {
  const Grid& g = solver.grid();
  double sum = 0;
  for (int i = 0; i < g.nx; ++i) {
    const double s0 = solver.stress()[6 * g.cell(i, 0, 0) + 2], s1 = solver.stress()[6 * g.cell(i, 0, 1) + 2];
    sum += 1.5 * s0 - 0.5 * s1;
  }
  return sum / g.nx;
}

inline double max_speed(const ContinuumSolver& solver) {
  double m = 0;
  const auto& u = solver.node_velocity();
  for (size_t n = 0; n < u.size() / 3; ++n)
    m = std::max(m, std::sqrt(u[3 * n] * u[3 * n] + u[3 * n + 1] * u[3 * n + 1] + u[3 * n + 2] * u[3 * n + 2]));
  return m;
}

}  // namespace granflow::test
