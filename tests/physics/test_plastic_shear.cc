// Verification 3: simple shear of a patch, local rheology (material.rheology = "local"). Past yield the stress carries
// tau_bar = mu_y(phi) p (1e-6 relative) with p unchanged; below yield the
// response is elastic with shear modulus G (1 %). The expected friction is
// written here from the stated laws and the default numbers (DESIGN.md §3),
// not taken from the YieldLaw under test:
//   mu_y(phi) = clamp(0.40 + 4 (phi - 0.60), 0.05, 1.0)
//   mu(I)     = mu_y + (mu_2 - mu_y) / (I_0 / I + 1),  mu_2 = 0.9, I_0 = 0.3,
//   I = gamma_dot d / sqrt(p / rho_s),  rho_s = 6 / pi.
// And the radial return on symmetric components (what the solver runs) against
// the matrix form, on random stresses: elastic, plastic and disconnected alike.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "model/continuum/yield_law.hh"
#include "scenes.hh"

namespace granflow {
namespace {

struct ShearResult {
  double p, tau_bar, sxz;
};

/// The default Drucker-Prager friction, from its formula.
double mu_y_closed_form(double phi) { return std::clamp(0.40 + 4.0 * (phi - 0.60), 0.05, 1.0); }

ShearResult shear_patch(double strain, double phi, double rate = 0.05, bool rate_dependent = false) {
  Scene s = test::patch(4, 4, 1.0);
  s.material.phi = phi;
  s.yield = YieldParams{};  // the default, phi-dependent Drucker-Prager law
  s.material.rheology = "local";  // the return onto mu_y (the nonlocal update: test_nonlocal_fluidity)
  s.dilatancy.enabled = false;    // the shear part alone, p unchanged (the volume change: test_dilatancy)
  s.yield.rate_dependent = rate_dependent;
  ContinuumSolver solver(s);
  test::set_uniform_stress(solver, -10.0 * Eigen::Matrix3d::Identity());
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
    const double mu_y = mu_y_closed_form(phi);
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

TEST(PlasticShear, RateDependentFrictionFollowsMuOfI) {
  // Simple shear u_x = rate z: gamma_dot = sqrt(2 D':D') = rate. At the rate
  // where I = I_0, mu(I) lies halfway between mu_y and mu_2.
  const double p = 10.0, rho_s = 6.0 / M_PI, mu_2 = 0.9, i_0 = 0.3;
  const double mu_y = mu_y_closed_form(0.6);  // 0.40
  const double rate_at_i0 = i_0 * std::sqrt(p / rho_s);
  for (double factor : {0.1, 1.0, 10.0}) {
    const double rate = factor * rate_at_i0;
    const ShearResult r = shear_patch(0.5, 0.6, rate, true);
    // I = factor I_0: mu(I) = mu_y + (mu_2 - mu_y) factor / (1 + factor).
    const double expected = mu_y + (mu_2 - mu_y) * factor / (1 + factor);
    std::printf("I / I_0 %.1f: tau_bar/p %.6f, mu(I) %.6f\n", factor, r.tau_bar / r.p, expected);
    EXPECT_NEAR(r.tau_bar / r.p, expected, 1e-6);
  }
  // At I = I_0 the friction is halfway between mu_y and mu_2 (0.65).
  const ShearResult at_i0 = shear_patch(0.5, 0.6, rate_at_i0, true);
  EXPECT_NEAR(at_i0.tau_bar / at_i0.p, 0.65, 1e-6);
}

TEST(PlasticShear, SymmetricReturnEqualsTheMatrixForm) {
  YieldParams params;
  params.rate_dependent = true;
  const YieldLaw law(params);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0), phi(0.5, 0.7);
  double worst = 0;
  int outcomes[3] = {0, 0, 0};
  for (int n = 0; n < 3000; ++n) {
    SymTensor s;
    const double p = 20.0 * uniform(rng) + 5.0;  // some tensile (p < 0): disconnected
    for (int q = 0; q < 6; ++q) s[q] = (q < 3 ? -p : 0.0) + 10.0 * uniform(rng);
    Eigen::Matrix3d m;
    m << s[0], s[5], s[4], s[5], s[1], s[3], s[4], s[3], s[2];
    const double packing = phi(rng), rate = 0.2 * (uniform(rng) + 1.0);
    const YieldOutcome a = law.return_to_yield(s, packing, rate), b = law.return_to_yield(m, packing, rate);
    EXPECT_EQ(int(a), int(b)) << "stress " << n;
    ++outcomes[int(a)];
    const int row[6] = {0, 1, 2, 1, 0, 0}, col[6] = {0, 1, 2, 2, 2, 1};
    for (int q = 0; q < 6; ++q) worst = std::max(worst, std::abs(s[q] - m(row[q], col[q])) / 30.0);
  }
  std::printf("symmetric return against the matrix form: %.3g (relative to 30); elastic %d plastic %d disconnected %d\n",
              worst, outcomes[0], outcomes[1], outcomes[2]);
  EXPECT_LE(worst, 1e-14);
  for (int o : outcomes) EXPECT_GT(o, 100);
}

}  // namespace
}  // namespace granflow
