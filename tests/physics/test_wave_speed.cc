// Verification 1: a small velocity pulse in a frictionless column travels at
// the P-wave speed c_p = sqrt((K + 4G/3) / rho) within 3 %.
//
// A 160 d column of elastic material (no yield) is relaxed to equilibrium under
// gravity, so it is pre-compressed and at rest, then gets a Gaussian pulse of
// u_z (0.01: its stress, rho c u, is far below the pre-stress); the pulse splits into an upward and a
// downward wave. The upward peak is located (parabolic sub-node fit) at two
// times; its speed is their difference quotient.
#include <gtest/gtest.h>

#include "scenes.hh"

namespace granflow {
namespace {

/// z of the largest u_z along the middle node column, refined by a parabola.
double peak_height(const ContinuumSolver& solver, double z_min) {
  const Grid& g = solver.grid();
  const int i = g.nx / 2;
  int best = -1;
  double best_u = -1;
  for (int k = 1; k < g.nz; ++k) {
    if (g.node_z(k) < z_min) continue;
    const double u = solver.node_velocity()[3 * g.node(i, 0, k) + 2];
    if (u > best_u) best_u = u, best = k;
  }
  const auto u = [&](int k) { return solver.node_velocity()[3 * g.node(i, 0, k) + 2]; };
  const double a = u(best - 1), b = u(best), c = u(best + 1);
  const double shift = 0.5 * (a - c) / (a - 2 * b + c);
  return g.node_z(best) + shift * g.h;
}

double measured_wave_speed(double h, double bulk, double shear) {
  Scene s = test::patch(2, int(160 / h), h);
  s.physics.gravity = 1.0;
  s.material.fill_height = s.container.height;
  s.material.bulk_modulus = bulk;
  s.material.shear_modulus = shear;
  s.walls.mu = s.walls.base_mu = 0.0;
  s.numerics.relax_tolerance = 1e-6;  // at rest well below the pulse
  ContinuumSolver solver(s);
  solver.relax_to_equilibrium();
  const double z0 = 40, width = 4, amplitude = 1e-2;
  test::set_node_velocity(solver, [&](double, double, double z) {
    return Eigen::Vector3d(0, 0, amplitude * std::exp(-std::pow((z - z0) / width, 2)));
  });
  const double c = solver.wave_speed();
  const double t1 = 20 / c, t2 = 100 / c;  // upward peak near z = 60 and 140
  solver.advance_to(t1);
  const double time1 = solver.time(), z1 = peak_height(solver, z0);
  solver.advance_to(t2);
  const double time2 = solver.time(), z2 = peak_height(solver, z0);
  std::printf("  peak z %.3f at t %.4f, z %.3f at t %.4f\n", z1, time1, z2, time2);
  return (z2 - z1) / (time2 - time1);
}

TEST(WaveSpeed, PulseTravelsAtPWaveSpeed) {
  const std::pair<double, double> soft{2000.0, 1000.0}, stiff{5000.0, 500.0};  // (K, G)
  for (auto [h, moduli] : {std::pair{1.0, soft}, std::pair{1.0, stiff}, std::pair{0.5, soft}}) {
    {
      const auto [bulk, shear] = moduli;
      const double expected = std::sqrt((bulk + 4 * shear / 3) / (kSolidDensity * 0.6));
      const double measured = measured_wave_speed(h, bulk, shear);
      const double error = measured / expected - 1;
      std::printf("h %.2f K %.0f G %.0f: c measured %.4f expected %.4f error %+.3f %%\n", h, bulk, shear, measured,
                  expected, 100 * error);
      EXPECT_LT(std::abs(error), 0.03) << "h " << h << " K " << bulk << " G " << shear;
    }
  }
}

}  // namespace
}  // namespace granflow
