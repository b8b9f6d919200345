// The reinitialisation of the level set (model/continuum/level_set.hh): a
// linear field with the wrong slope comes back as the planar signed distance
// with the same contour, exactly (the first-order marching is exact for a
// plane), away from the borders where the contour leaves the grid.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "model/continuum/level_set.hh"

namespace granflow {
namespace {

Grid grid_xz(int nx, int nz, double h) {
  Grid g;
  g.nx = nx, g.ny = 1, g.nz = nz, g.h = h, g.hy = 8;
  return g;
}

TEST(LevelSet, APlanarSignedDistanceIsKeptExactlyNextToItsContour) {
  const Grid g = grid_xz(24, 24, 0.5);
  // Plane through (6.1, 5.3) with normal at 35 degrees from z: psi = n . (x - x0).
  const double nx = std::sin(0.61), nz = std::cos(0.61);
  std::vector<double> exact(g.cells()), psi(g.cells());
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const size_t c = g.cell(i, 0, k);
      exact[c] = nx * (g.cell_x(i) - 6.1) + nz * (g.cell_z(k) - 5.3);
      psi[c] = 3.0 * exact[c];  // the same contour, not a distance: |grad psi| = 3
    }
  reinitialize_level_set(g, psi);
  double worst_interface = 0, worst_band = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const size_t c = g.cell(i, 0, k);
      EXPECT_EQ(psi[c] < 0, exact[c] < 0);
      const double error = std::abs(psi[c] - exact[c]);
      if (std::abs(exact[c]) < g.h * std::max(std::abs(nx), std::abs(nz)))
        worst_interface = std::max(worst_interface, error);  // a neighbour across the contour
      // Away from the borders, where the contour leaves the grid and the marching has no upwind side.
      const bool inside = i >= 4 && i < g.nx - 4 && k >= 4 && k < g.nz - 4;
      if (inside && std::abs(exact[c]) < 4 * g.h) worst_band = std::max(worst_band, error);
    }
  std::printf("planar: interface error %.3g d, band (4 h, inside) error %.3g d (h %.2f)\n", worst_interface, worst_band, g.h);
  EXPECT_LT(worst_interface, 1e-12);
  EXPECT_LT(worst_band, 1e-9);  // the marching is exact for a plane too
}

}  // namespace
}  // namespace granflow
