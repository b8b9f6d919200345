// Dilatancy (model/continuum/dilatancy.hh) in homogeneous simple shear, against
// the closed form of the continuum alone. The expected values are written here
// from the stated law, not taken from the code under test:
//
//   tr Dp = beta gamma_dot_p,  beta = K_dil (phi - phi_eq),  phi_eq = phi_c - a_phi I,
//   I = gamma_dot_p d / sqrt(p / rho_s),  rho_s = 6 / pi.
//
// A patch under the nonlocal rheology is sheared at gamma_dot (u_x = gamma_dot z)
// and drained: a servo on the measured pressure adds the expansion
// u = (eps / 2) (x, 0, z) that holds p at p0, so the divergence it applies is
// the plastic volume change the stress update put into the pressure; phi
// follows continuity, d phi / dt = -phi tr D. In steady shear
// (gamma_dot_p = gamma_dot, I fixed) that is d phi / dt = -K_dil phi (phi - phi_eq)
// gamma_dot_p, whose solution relaxes 1/phi - 1/phi_eq exponentially at
//   r = K_dil phi_eq gamma_dot,
// from above (dilation) or below (compaction).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "model/continuum/dilatancy.hh"
#include "model/continuum/yield_law.hh"
#include "scenes.hh"

namespace granflow {
namespace {

constexpr double kRhoS = 6.0 / M_PI;

struct ShearHistory {
  std::vector<double> t, phi, p;
};

/// Drained simple shear at inertial number `inertial` (pressure p0 = 10) from phi0.
ShearHistory drained_shear(double phi0, double inertial, const DilatancyParams& law, double duration) {
  const double p0 = 10.0, dt = 0.005, gamma_dot = inertial * std::sqrt(p0 / kRhoS);
  Scene s = test::patch(4, 4, 1.0);
  s.material.phi = phi0;
  s.material.rheology = "nonlocal";
  s.yield = YieldParams{};  // mu_s = mu_y(phi) = 0.40 + 4 (phi - 0.60)
  s.nonlocal.tolerance = 1e-12;
  s.dilatancy = law;
  s.dilatancy.enabled = true;
  ContinuumSolver solver(s);
  const double K = s.material.bulk_modulus;
  test::set_uniform_stress(solver, -p0 * Eigen::Matrix3d::Identity());
  solver.state().dt = dt;
  ShearHistory h;
  double phi = phi0, eps = 0.0, p_last = p0;
  const int steps = int(std::lround(duration / dt));
  for (int n = 0; n < steps; ++n) {
    test::set_node_velocity(solver, [&](double x, double, double z) {
      return Eigen::Vector3d(gamma_dot * (z - 2.0) + 0.5 * eps * (x - 2.0), 0, 0.5 * eps * (z - 2.0));
    });
    for (double& f : solver.state().phi) f = phi;
    solver.update_stress(true);
    phi *= std::exp(-eps * dt);  // continuity with the divergence applied this step
    const double p = pressure(stress_matrix(solver.stress(), solver.grid().cell(1, 0, 1)));
    // Servo: this step's pressure change is K dt (tr Dp - eps); estimate tr Dp from
    // it and apply that plus half the pressure error as the next divergence.
    const double plastic = eps + (p - p_last) / (K * dt);
    eps = plastic + 0.5 * (p - p0) / (K * dt);
    p_last = p;
    h.t.push_back((n + 1) * dt);
    h.phi.push_back(phi);
    h.p.push_back(p);
  }
  return h;
}

/// Least-squares slope of ln|1/phi - 1/phi_eq| against t while it is between
/// e^-1 and e^-5 of its first value (the steady-shear part of the approach).
double approach_rate(const ShearHistory& h, double phi_eq) {
  const double first = std::log(std::abs(1.0 / h.phi[20] - 1.0 / phi_eq));
  double st = 0, sy = 0, stt = 0, sty = 0;
  int n = 0;
  for (size_t i = 0; i < h.t.size(); ++i) {
    const double y = std::log(std::abs(1.0 / h.phi[i] - 1.0 / phi_eq));
    if (y > first - 1.0 || y < first - 5.0) continue;
    st += h.t[i], sy += y, stt += h.t[i] * h.t[i], sty += h.t[i] * y, ++n;
  }
  EXPECT_GT(n, 100);
  return -(n * sty - st * sy) / (n * stt - st * st);
}

TEST(Dilatancy, DrainedSimpleShearApproachesPhiEqAtTheStatedRate) {
  DilatancyParams law;
  law.k = 4.0;
  law.phi_c = 0.60;
  law.a_phi = 0.2;
  for (const double inertial : {0.05, 0.1}) {
    const double phi_eq = law.phi_c - law.a_phi * inertial;
    const double gamma_dot = inertial * std::sqrt(10.0 / kRhoS), rate = law.k * phi_eq * gamma_dot;
    for (const double phi0 : {0.62, 0.55}) {  // denser: expands; looser: compacts
      const ShearHistory h = drained_shear(phi0, inertial, law, 8.0 / rate);
      const double measured = approach_rate(h, phi_eq);
      std::printf("I %.2f, phi0 %.2f: phi -> %.6f (phi_eq %.6f), rate %.5f (K_dil phi_eq gamma_dot %.5f), p %.6f\n",
                  inertial, phi0, h.phi.back(), phi_eq, measured, rate, h.p.back());
      EXPECT_NEAR(h.phi.back(), phi_eq, 2e-4);
      EXPECT_NEAR(measured / rate, 1.0, 0.01);
      EXPECT_NEAR(h.p.back(), 10.0, 1e-3);
      // Monotone: dilation never overshoots phi_eq, compaction never undershoots it.
      for (double phi : h.phi) EXPECT_GE((phi - phi_eq) * (phi0 - phi_eq), -1e-9);
    }
  }
}

TEST(Dilatancy, UndrainedShearOfDenseMaterialRaisesThePressure) {
  // At fixed volume (no servo) a cell denser than phi_eq presses outwards: each
  // plastic step adds K dt beta gamma_dot_p to p, so p rises; looser, it falls.
  for (const double phi0 : {0.62, 0.56}) {
    Scene s = test::patch(4, 4, 1.0);
    s.material.phi = phi0;
    s.material.rheology = "nonlocal";
    s.yield = YieldParams{};
    s.dilatancy.enabled = true;
    ContinuumSolver solver(s);
    test::set_uniform_stress(solver, -10.0 * Eigen::Matrix3d::Identity());
    test::set_node_velocity(solver, [](double, double, double z) { return Eigen::Vector3d(0.2 * (z - 2.0), 0, 0); });
    solver.state().dt = 0.005;
    for (int n = 0; n < 400; ++n) solver.update_stress(true);
    const double p = pressure(stress_matrix(solver.stress(), 0));
    std::printf("phi %.2f: p 10 -> %.6f\n", phi0, p);
    if (phi0 > 0.6)
      EXPECT_GT(p, 10.5);
    else
      EXPECT_LT(p, 9.5);
  }
}

TEST(Dilatancy, PressureSolvesTheImplicitUpdate) {
  DilatancyParams law;
  const double K = 2000, dt = 0.01;
  for (const double p_tr : {0.5, 10.0})
    for (const double phi : {0.50, 0.60, 0.63})
      for (const double rate : {0.01, 0.5, 3.0}) {
        const double p = dilated_pressure(law, p_tr, phi, rate, K, dt);
        ASSERT_GT(p, 0.0);
        const double inertial = rate / std::sqrt(p / kRhoS);
        const double expected = p_tr + K * dt * law.k * (phi - (law.phi_c - law.a_phi * inertial)) * rate;
        EXPECT_NEAR(p, expected, 1e-10 * std::max(1.0, p)) << p_tr << " " << phi << " " << rate;
      }
  // Without the I term (a_phi = 0) a compaction larger than p_tr stops at p = 0 (no tension).
  law.a_phi = 0.0;
  EXPECT_EQ(dilated_pressure(law, 1.0, 0.5, 1.0, K, dt), 0.0);
  EXPECT_EQ(dilated_pressure(law, 1.0, 0.5, 0.0, K, dt), 1.0);
}

}  // namespace
}  // namespace granflow
