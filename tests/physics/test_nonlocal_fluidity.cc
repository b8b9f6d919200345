// The nonlocal granular fluidity (model/continuum/fluidity.hh) against closed
// forms; the expected values are written here from the equations, not taken
// from the code under test.
//
// 1. The fluidity solve, (1 - xi^2 lap) g = g_loc with dg/dn = 0, on a planar
//    layer 0 < x < L: a flowing part x < W with g_loc = g1 and a creeping part
//    x > W (mu < mu_s, g_loc = 0), one xi. Closed form
//      x < W:  g = g1 - g1 sinh((L - W)/xi) cosh(x/xi) / sinh(L/xi)
//      x > W:  g = g1 sinh(W/xi) cosh((L - x)/xi) / sinh(L/xi)
//    (g decays like exp(-(x - W)/xi) into the creeping part). The layer is
//    ended by cells outside the material (a free surface, Neumann) and has
//    empty rows above it; the profile must converge at second order in h.
// 2. The stress update at a point (uniform pure shear, so lap g = 0):
//    trial tau_tr = tau_0 + G gamma_dot dt; the implicit local friction
//      mu = (mu_tr + c mu_s) / (1 + c),  c = G dt / (b d sqrt(p rho_s)),
//      g = sqrt(p / (rho_s d^2)) (mu - mu_s) / (b mu),
//      tau = tau_tr p / (p + G dt g)  (= mu p),
//    and in steady shear mu -> mu_s + b I, I = gamma_dot d / sqrt(p / rho_s).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "model/continuum/fluidity.hh"
#include "model/continuum/yield_law.hh"
#include "scenes.hh"

namespace granflow {
namespace {

constexpr double kRhoS = 6.0 / M_PI;

struct LayerResult {
  double max_error = 0;  ///< largest |g - closed form| / g1 over the layer's cells
};

/// Planar layer of length L = 20 d along x, flowing for x < W = 5 d, xi = 3 d,
/// on cells of size h; a grid 4 cells longer (outside the material) and three
/// rows high, the top row empty.
LayerResult layer(double h) {
  const double L = 20.0, W = 5.0, xi = 3.0, g1 = 0.7;
  const int n = int(std::lround(L / h));
  Grid g;
  g.nx = n + 4;
  g.ny = 1;
  g.nz = 3;
  g.h = h;
  g.hy = h;
  std::vector<char> material(g.cells(), 0);
  std::vector<double> g_loc(g.cells(), 0.0), inv_xi2(g.cells(), 1.0 / (xi * xi)), fluidity(g.cells(), 0.0);
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < n; ++i) {
      const size_t c = g.cell(i, 0, k);
      material[c] = 1;
      if (g.cell_x(i) < W) g_loc[c] = g1;
    }
  // Warm start away from the answer, and something outside the material to be cleared.
  for (size_t c = 0; c < g.cells(); ++c) fluidity[c] = 0.3;
  const FluiditySolveReport report = solve_fluidity(g, material, g_loc, inv_xi2, 1e-13, 10000, fluidity);
  EXPECT_LE(report.residual, 1e-13);
  LayerResult r;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const size_t c = g.cell(i, 0, k);
      if (!material[c]) {
        EXPECT_EQ(fluidity[c], 0.0) << "outside the material, cell " << i << ", " << k;
        continue;
      }
      const double x = g.cell_x(i);
      const double exact = x < W ? g1 - g1 * std::sinh((L - W) / xi) * std::cosh(x / xi) / std::sinh(L / xi)
                                 : g1 * std::sinh(W / xi) * std::cosh((L - x) / xi) / std::sinh(L / xi);
      r.max_error = std::max(r.max_error, std::abs(fluidity[c] - exact) / g1);
    }
  return r;
}

TEST(NonlocalFluidity, PlanarLayerDecaysWithXiAtSecondOrder) {
  std::vector<double> errors;
  for (double h : {0.5, 0.25, 0.125, 0.0625}) {
    errors.push_back(layer(h).max_error);
    std::printf("h %.3f: max |g - closed form| / g1 = %.3e\n", h, errors.back());
  }
  for (size_t n = 1; n < errors.size(); ++n) {
    const double order = std::log2(errors[n - 1] / errors[n]);
    std::printf("order %.3f\n", order);
    EXPECT_GT(order, 1.85);
    EXPECT_LT(order, 2.1);
  }
  EXPECT_LT(errors.back(), 1e-3);
}

TEST(NonlocalFluidity, ZeroSourceGivesZeroFluidity) {
  Grid g;
  g.nx = 6, g.ny = 1, g.nz = 4, g.h = g.hy = 1.0;
  std::vector<char> material(g.cells(), 1);
  std::vector<double> g_loc(g.cells(), 0.0), inv_xi2(g.cells(), 0.01), fluidity(g.cells(), 0.5);
  solve_fluidity(g, material, g_loc, inv_xi2, 1e-10, 100, fluidity);
  for (double v : fluidity) EXPECT_EQ(v, 0.0);
}

// The solver keeps its neighbour lists while the material mask holds still:
// a solver reused over a sequence of masks (some repeated) must give the bits
// of a fresh solver on every solve, and build its lists only when the mask changes.
TEST(NonlocalFluidity, ReusedSolverGivesTheBitsOfAFreshOne) {
  Grid g;
  g.nx = 12, g.ny = 1, g.nz = 9, g.h = g.hy = 2.5;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> g_loc(g.cells()), inv_xi2(g.cells());
  auto mask_below = [&](int top) {  // material up to row `top`, less one notch
    std::vector<char> m(g.cells(), 0);
    for (int k = 0; k < top; ++k)
      for (int i = 0; i < g.nx; ++i) m[g.cell(i, 0, k)] = !(k == top - 1 && i == 4);
    return m;
  };
  const std::vector<std::vector<char>> masks = {mask_below(7), mask_below(7), mask_below(6), mask_below(6),
                                                mask_below(7)};
  FluiditySolver reused;
  std::vector<double> warm_reused(g.cells(), 0.1), warm_fresh(g.cells(), 0.1);
  for (const std::vector<char>& material : masks) {
    for (size_t c = 0; c < g.cells(); ++c) {
      g_loc[c] = 0.5 * uniform(rng);
      inv_xi2[c] = 0.01 + 0.1 * uniform(rng);
    }
    const FluiditySolveReport a = reused.solve(g, material, g_loc, inv_xi2, 1e-6, 100, warm_reused);
    const FluiditySolveReport b = solve_fluidity(g, material, g_loc, inv_xi2, 1e-6, 100, warm_fresh);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.residual, b.residual);
    for (size_t c = 0; c < g.cells(); ++c) EXPECT_EQ(warm_reused[c], warm_fresh[c]) << "cell " << c;
  }
  EXPECT_EQ(reused.system_builds(), 3);  // masks 7, 6, 7
}

/// Parameters of the point tests: a patch at p = 10 under uniform pure shear.
struct PointCase {
  double p = 10.0, mu_s = 0.40, b = 0.9377, G = 2000.0, rate = 0.0;  // rate: e of u = (e x, 0, -e z)
};

Scene nonlocal_patch(const PointCase& pc) {
  Scene s = test::patch(4, 4, 1.0);
  s.material.phi = 0.6;
  s.material.shear_modulus = pc.G;
  s.material.rheology = "nonlocal";
  s.yield = YieldParams{};  // mu_s = mu_y(0.6) = mu_0 = 0.40
  s.nonlocal.b = pc.b;
  s.nonlocal.delta_mu = 0.0;  // the papers' linear law (the saturating one: its own test below)
  s.nonlocal.tolerance = 1e-14;
  s.dilatancy.enabled = false;  // the shear part alone, p unchanged (the volume change: test_dilatancy)
  return s;
}

TEST(NonlocalStress, OneStepMatchesTheImplicitClosedForm) {
  PointCase pc;
  pc.rate = 0.5;
  const double dt = 0.02, gamma_dot = 2 * pc.rate;  // sqrt(2 D':D') for D = diag(e, 0, -e)
  ContinuumSolver solver(nonlocal_patch(pc));
  // Start at tau_0 = 0.5 p in the xx-zz deviator (s = diag(t, 0, -t), tau_bar = t).
  const double tau_0 = 0.5 * pc.p;
  Eigen::Matrix3d sigma0 = -pc.p * Eigen::Matrix3d::Identity();
  sigma0(0, 0) += tau_0;
  sigma0(2, 2) -= tau_0;
  test::set_uniform_stress(solver, sigma0);
  test::set_node_velocity(solver, [&](double x, double, double z) { return Eigen::Vector3d(pc.rate * x, 0, -pc.rate * z); });
  solver.state().dt = dt;
  solver.update_stress(true);

  const double tau_tr = tau_0 + pc.G * gamma_dot * dt, mu_tr = tau_tr / pc.p;
  const double c = pc.G * dt / (pc.b * std::sqrt(pc.p * kRhoS));
  const double mu = (mu_tr + c * pc.mu_s) / (1 + c);
  const double g = std::sqrt(pc.p / kRhoS) * (mu - pc.mu_s) / (pc.b * mu);
  const double tau = tau_tr * pc.p / (pc.p + pc.G * dt * g);
  ASSERT_GT(mu_tr, pc.mu_s);
  for (size_t cell = 0; cell < solver.grid().cells(); ++cell) {
    const Eigen::Matrix3d m = stress_matrix(solver.stress(), cell);
    EXPECT_NEAR(pressure(m), pc.p, 1e-12 * pc.p);
    EXPECT_NEAR(shear_stress(m), tau, 1e-12 * tau) << "cell " << cell;
    EXPECT_NEAR(solver.state().fluidity[cell], g, 1e-10 * g) << "cell " << cell;
  }
  const Eigen::Matrix3d m = stress_matrix(solver.stress(), 0);
  std::printf("tau_tr %.9f -> tau %.9f (mu %.9f, expected %.9f); g %.9f; plastic rate %.9f = g mu %.9f\n", tau_tr,
              shear_stress(m), shear_stress(m) / pc.p, mu, solver.state().fluidity[0],
              (tau_tr - shear_stress(m)) / (pc.G * dt), g * mu);
  // The implicit update is consistent: tau = mu p, and the plastic shear rate is g mu.
  EXPECT_NEAR(tau / pc.p, mu, 1e-12);
  EXPECT_NEAR((tau_tr - shear_stress(m)) / (pc.G * dt), g * mu, 1e-9);
}

TEST(NonlocalStress, BelowMuSIsElastic) {
  PointCase pc;
  pc.rate = 0.01;
  ContinuumSolver solver(nonlocal_patch(pc));
  test::set_uniform_stress(solver, -pc.p * Eigen::Matrix3d::Identity());
  test::set_node_velocity(solver, [&](double x, double, double z) { return Eigen::Vector3d(pc.rate * x, 0, -pc.rate * z); });
  solver.state().dt = 0.01;
  for (int n = 0; n < 8; ++n) solver.update_stress(true);  // tau = G gamma_dot t = 3.2 < mu_s p = 4
  const double expected = pc.G * 2 * pc.rate * 0.08;
  EXPECT_NEAR(shear_stress(stress_matrix(solver.stress(), 0)), expected, 1e-9 * expected);
  EXPECT_EQ(solver.state().fluidity[0], 0.0);
}

/// tau_bar / p after 20 tau of pure shear at inertial number I from rest at
/// pressure p, with the saturating law's delta_mu (0: the linear law).
double steady_shear_friction(double inertial, double delta_mu) {
  PointCase pc;
  pc.rate = 0.5 * inertial * std::sqrt(pc.p / kRhoS);  // gamma_dot = 2 e
  Scene scene = nonlocal_patch(pc);
  scene.nonlocal.delta_mu = delta_mu;
  ContinuumSolver solver(scene);
  test::set_uniform_stress(solver, -pc.p * Eigen::Matrix3d::Identity());
  test::set_node_velocity(solver, [&](double x, double, double z) { return Eigen::Vector3d(pc.rate * x, 0, -pc.rate * z); });
  solver.state().dt = 0.005;
  for (int n = 0; n < 4000; ++n) solver.update_stress(true);
  return shear_stress(stress_matrix(solver.stress(), 0)) / pc.p;
}

TEST(NonlocalStress, SteadyShearFollowsMuSPlusBI) {
  const PointCase pc;
  for (double inertial : {0.01, 0.05, 0.2}) {
    const double mu = steady_shear_friction(inertial, 0.0);
    std::printf("I %.3f: tau_bar / p %.9f, mu_s + b I %.9f\n", inertial, mu, pc.mu_s + pc.b * inertial);
    EXPECT_NEAR(mu, pc.mu_s + pc.b * inertial, 1e-8);
  }
}

TEST(NonlocalStress, SteadyShearFollowsTheSaturatingLawWithDeltaMu) {
  // nonlocal.delta_mu = D: mu = mu_s + D / (I_0 / I + 1), I_0 = D / b, which
  // starts as mu_s + b I and stays below mu_s + D however fast the shear
  // (Jop et al. 2006; D 0.26 for glass beads). I = 5 would need mu 5.1 under
  // the linear law.
  const PointCase pc;
  const double D = 0.26, i0 = D / pc.b;
  for (double inertial : {0.01, 0.2, 1.0, 5.0}) {
    const double mu = steady_shear_friction(inertial, D), expected = pc.mu_s + D / (i0 / inertial + 1.0);
    std::printf("I %.3f: tau_bar / p %.9f, mu_s + D / (I_0 / I + 1) %.9f (linear law %.4f)\n", inertial, mu, expected,
                pc.mu_s + pc.b * inertial);
    EXPECT_NEAR(mu, expected, 1e-8);
    EXPECT_LT(mu, pc.mu_s + D);
  }
}

}  // namespace
}  // namespace granflow
