// The initial equilibrium on a fine grid (issue 12's grid convergence asks
// for h = 0.833): the DEM reference pile of config/silo_w40.toml, 14,784
// particles with a rough top layer, at h = 2.5 / 3, where a cell of 0.83 x 8
// x 0.83 d holds ~6 particle centres. With the deposit coarse-grained over
// 1 d (discrete.phi_smoothing, the default) for the density, the yield and
// the surface nudge, it reaches the default tolerance (measured 1,018 steps,
// 0.7 s, with the damping adapted to the remaining motion; 13,463 steps with
// the fixed damping of the fill's slowest mode before it); with the raw
// deposit it stalled at residual 0.68 (cells below phi_sep from the counting
// noise), and with the nudge on the raw deposit at 1.5e-3 (docs/calibration.md,
// "The start on fine grids").
#include <gtest/gtest.h>

#include <cstdio>

#include "io/packing_cache.hh"
#include "io/scene_file.hh"
#include "model/coupled_model.hh"

namespace granflow {
namespace {

TEST(FineGridStart, TheDemPileReachesTheInitialEquilibriumAtHOfPoint833) {
  Scene s = load_scene(GRANFLOW_SOURCE_DIR "/config/silo_w40.toml");
  s.grid.h = 2.5 / 3;
  s.numerics.relax_max_steps = 3000;  // three times what it takes
  CoupledModel model(s, initial_packing(s, ""));  // the scene's packing file
  ASSERT_EQ(model.continuum().grid().nx, 48);
  EquilibriumReport report;
  ASSERT_NO_THROW(report = model.relax_to_equilibrium());
  std::printf("h = %.4f d: %ld relaxation steps, bulk residual %.3g (tolerance %.3g)\n", s.grid.h, long(report.steps),
              report.residual, s.numerics.relax_tolerance);
  EXPECT_TRUE(report.converged);
  EXPECT_LT(report.residual, s.numerics.relax_tolerance);
}

}  // namespace
}  // namespace granflow
