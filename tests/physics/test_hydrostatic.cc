// Verification 4: hydrostatic column. With frictionless walls and base, a
// column whose fill height H is not on a cell face settles (damped dynamic
// relaxation, residual < 1e-6) to a basal sigma_zz = -g int_0^H rho(z) dz
// within 2 %, converging at first order or better in h. phi varies linearly
// with height (0.64 at the base to 0.56 at the top), so the exact stress is
// quadratic in z and the discretisation error does not vanish trivially.
#include <gtest/gtest.h>

#include "scenes.hh"

namespace granflow {
namespace {

constexpr double kFill = 21.3;  // not on a face for h = 2.5, 1.25, 0.625

double basal_error(double h) {
  Scene s = test::column(10.0, kFill, h);
  s.material.phi_profile = {{0.0, 0.64}, {kFill, 0.56}};
  // Relaxed well below the required 1e-4 so the convergence in h is not hidden
  // by the relaxation's own error (~1e-4 relative in the basal stress).
  s.numerics.relax_tolerance = 1e-6;
  ContinuumSolver solver(s);
  const EquilibriumReport r = solver.relax_to_equilibrium();
  EXPECT_TRUE(r.converged);
  const double exact = -kSolidDensity * 1.0 * kFill * 0.5 * (0.64 + 0.56);
  const double error = test::basal_szz(solver) / exact - 1;
  std::printf("h %.4f: relaxation %ld steps, residual %.2g; basal szz %.5f exact %.5f error %+.3e\n", h, r.steps,
              r.residual, test::basal_szz(solver), exact, error);
  return std::abs(error);
}

TEST(Hydrostatic, BasalStressConvergesAtFirstOrder) {
  const double e1 = basal_error(2.5), e2 = basal_error(1.25), e3 = basal_error(0.625);
  for (double e : {e1, e2, e3}) EXPECT_LT(e, 0.02);
  const double order12 = std::log2(e1 / e2), order23 = std::log2(e2 / e3);
  std::printf("observed order: %.2f (2.5 -> 1.25), %.2f (1.25 -> 0.625)\n", order12, order23);
  EXPECT_GT(order12, 0.9);
  EXPECT_GT(order23, 0.9);
}

TEST(Hydrostatic, ClosedColumnStaysAtRest) {
  Scene s = test::column(10.0, kFill, 2.5);
  ContinuumSolver solver(s);
  solver.relax_to_equilibrium();
  solver.advance_to(20.0);
  const double speed = test::max_speed(solver);
  std::printf("after 20 tau: max speed %.3g sqrt(g d)\n", speed);
  EXPECT_LT(speed, 1e-3);
}

}  // namespace
}  // namespace granflow
