// Verification 3: simple shear of a patch. Past yield the stress carries
// tau_bar = mu_y(phi) p (1e-6 relative) with p unchanged; below yield the
// response is elastic with shear modulus G (1 %).
#include <gtest/gtest.h>

#include "model/yield_law.hh"
#include "scenes.hh"

namespace granflow {
namespace {

struct ShearResult {
  double p, tau_bar, sxz;
};

ShearResult shear_patch(double strain, double phi) {
  Scene s = test::patch(4, 4, 1.0);
  s.material.phi = phi;
  s.yield = YieldParams{};  // the default, phi-dependent Drucker-Prager law
  ContinuumSolver solver(s);
  test::set_uniform_stress(solver, -10.0 * Eigen::Matrix3d::Identity());
  const double rate = 0.05;  // gamma_dot, 1/tau
  test::set_node_velocity(solver, [&](double, double, double z) { return Eigen::Vector3d(rate * (z - 2.0), 0, 0); });
  const int steps = 2000;
  solver.state().dt = strain / rate / steps;
  for (int n = 0; n < steps; ++n) solver.update_stress(false);
  const Eigen::Matrix3d m = stress_matrix(solver.stress(), solver.grid().cell(1, 0, 2));
  return {pressure(m), shear_stress(m), m(0, 2)};
}

TEST(PlasticShear, AtYieldCarriesMuYTimesPressure) {
  for (double phi : {0.56, 0.60, 0.63}) {
    const ShearResult r = shear_patch(0.5, phi);
    const double mu_y = YieldLaw(YieldParams{}).mu_y(phi);
    std::printf("phi %.2f: p %.9f tau_bar/p %.9f mu_y %.9f\n", phi, r.p, r.tau_bar / r.p, mu_y);
    EXPECT_NEAR(r.p, 10.0, 1e-6 * 10.0);
    EXPECT_NEAR(r.tau_bar / (mu_y * r.p), 1.0, 1e-6);
  }
}

TEST(PlasticShear, BelowYieldIsElasticWithShearModulus) {
  const double strain = 1e-3;  // tau = G strain = 1 < mu_y p = 4.5
  const ShearResult r = shear_patch(strain, 0.6);
  const double G = MaterialParams{}.shear_modulus;
  std::printf("sxz %.6f, G gamma %.6f\n", r.sxz, G * strain);
  EXPECT_NEAR(r.sxz / (G * strain), 1.0, 0.01);
  EXPECT_NEAR(r.p, 10.0, 1e-9);
}

}  // namespace
}  // namespace granflow
