// Verification 2: objectivity. A rigid rotation of a pre-stressed patch leaves
// the invariants p and tau_bar unchanged to 1e-9 relative per turn (the
// Hughes-Winget rotation is exactly orthogonal; the discrete gradient of a
// linear field is exact, so D = 0).
#include <gtest/gtest.h>

#include "model/yield_law.hh"
#include "scenes.hh"

namespace granflow {
namespace {

void check_rotation(int y_layers) {
  Scene s = test::patch(4, 4, 1.0, y_layers);
  ContinuumSolver solver(s);
  Eigen::Matrix3d sigma;
  sigma << -10, 0.7, 1.5,  //
      0.7, -8, -0.4,       //
      1.5, -0.4, -6;
  test::set_uniform_stress(solver, sigma);
  const double p0 = pressure(sigma), tau0 = shear_stress(sigma);
  const double omega = 0.3, xc = 2.0, zc = 2.0;  // about the y axis through the patch centre
  test::set_node_velocity(solver, [&](double x, double, double z) {
    return Eigen::Vector3d(omega * (z - zc), 0, -omega * (x - xc));
  });
  const int steps = 400;
  solver.state().dt = 2 * M_PI / omega / steps;  // one full turn
  for (int n = 0; n < steps; ++n) solver.update_stress(false);
  double worst_p = 0, worst_tau = 0;
  for (size_t c = 0; c < solver.grid().cells(); ++c) {
    const Eigen::Matrix3d m = stress_matrix(solver.stress(), c);
    worst_p = std::max(worst_p, std::abs(pressure(m) / p0 - 1));
    worst_tau = std::max(worst_tau, std::abs(shear_stress(m) / tau0 - 1));
  }
  std::printf("ny %d: after one turn |dp/p| %.3g |dtau/tau| %.3g\n", y_layers, worst_p, worst_tau);
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_tau, 1e-9);
  // The tensor itself did rotate: a quarter turn changes the components.
  const Eigen::Matrix3d half = rotate_objectively(sigma, (Eigen::Matrix3d() << 0, 0, omega, 0, 0, 0, -omega, 0, 0).finished(),
                                                  M_PI / 2 / omega);
  EXPECT_GT((half - sigma).norm(), 1.0);
}

TEST(Objectivity, RigidRotationKeepsInvariantsPlaneStrain) { check_rotation(1); }
TEST(Objectivity, RigidRotationKeepsInvariants3D) { check_rotation(3); }

}  // namespace
}  // namespace granflow
