// Verification 8: plane strain. A quasi-2D scene (nothing depends on y) run on
// a single y layer and on four layers gives the same fields to 1e-5 relative:
// relaxation to equilibrium, then the orifice opened for 1 tau of drainage.
// The depth is 4 h so the 4-layer grid's y spacing equals h and both runs take
// the same automatic steps.
//
// The bound is rounding amplified, not discretisation: the single layer takes
// the plane path (discrete_operators.hh: 4 nodes, y-pairs folded), which sums
// in another order than the 4-layer grid's 8 corners, and the nonlocal
// relaxation amplifies rounding: every phi scaled by 1 + 1e-15 r (r random in
// [-1, 1]) moves the relaxed stress by 3.3e-6 relative, after 1 tau 9e-7 (the
// local rheology: 1e-15). Measured here: stress 2.6e-6, velocity 4.7e-7, phi
// 1.1e-7, discharged mass 1.2e-6 (before the plane path the two grids did the
// same arithmetic and agreed to 2e-11).
#include <gtest/gtest.h>

#include "scenes.hh"

namespace granflow {
namespace {

Scene silo(int y_layers) {
  Scene s = test::column(30.0, 20.0, 2.5, 0.4);
  s.container.depth = 10.0;
  s.grid.y_layers = y_layers;
  s.orifice.center = 15.0;
  s.orifice.width = 6.0;
  s.orifice.open = true;
  // The discretisations are compared, not the solver: the fluidity solve is
  // converged tightly (at the default relative residual 1e-3 the two grids'
  // solves stop at different iterates, 6e-5 apart in stress).
  s.nonlocal.tolerance = 1e-10;
  return s;
}

/// Largest |a - b| over the fields of the two runs, relative to the largest |a|.
double relative_difference(const std::vector<double>& a2d, const std::vector<double>& a3d, const Grid& g2,
                           const Grid& g3, int components) {
  double diff = 0, scale = 0;
  for (int k = 0; k < g2.nz; ++k)
    for (int i = 0; i < g2.nx; ++i)
      for (int j = 0; j < g3.ny; ++j)
        for (int q = 0; q < components; ++q) {
          const double a = a2d[components * g2.cell(i, 0, k) + q], b = a3d[components * g3.cell(i, j, k) + q];
          diff = std::max(diff, std::abs(a - b));
          scale = std::max(scale, std::abs(a));
        }
  return scale > 0 ? diff / scale : diff;
}

TEST(PlaneStrain, OneLayerMatchesFourLayers) {
  ContinuumSolver one(silo(1)), four(silo(4));
  ASSERT_EQ(one.grid().ny, 1);
  ASSERT_EQ(four.grid().ny, 4);
  const EquilibriumReport r1 = one.relax_to_equilibrium(), r4 = four.relax_to_equilibrium();
  EXPECT_EQ(r1.steps, r4.steps);
  one.advance_to(1.0);
  four.advance_to(1.0);
  ASSERT_EQ(one.steps(), four.steps());
  const double d_stress = relative_difference(one.stress(), four.stress(), one.grid(), four.grid(), 6);
  const double d_velocity = relative_difference(one.cell_velocity(), four.cell_velocity(), one.grid(), four.grid(), 3);
  const double d_phi = relative_difference(one.phi(), four.phi(), one.grid(), four.grid(), 1);
  const double d_mass = std::abs(one.discharged_mass() / four.discharged_mass() - 1);
  std::printf("after 1 tau of drainage: relative differences stress %.2g velocity %.2g phi %.2g discharged %.2g\n",
              d_stress, d_velocity, d_phi, d_mass);
  EXPECT_GT(one.discharged_mass(), 0);
  EXPECT_LT(d_stress, 1e-5);
  EXPECT_LT(d_velocity, 1e-5);
  EXPECT_LT(d_phi, 1e-5);
  EXPECT_LT(d_mass, 1e-5);
}

}  // namespace
}  // namespace granflow
