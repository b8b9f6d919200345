// Verification 2: objectivity, through the solver. A pre-stressed block in
// rigid rotation (u = omega x (x - x_c) about y) is stepped by the solver's
// stress phase; the discrete gradient of a linear field is exact, so D = 0 and
// only the objective rotation changes the stress. Two checks:
//  - the components: after N steps of dt every cell holds Q sigma_0 Q^T, Q the
//    rotation about y by the Hughes-Winget angle theta_N = N 2 atan(omega dt / 2)
//    (the Cayley transform (I - dt W/2)^-1 (I + dt W/2) of W = omega K rotates by
//    exactly 2 atan(omega dt / 2) per step), to 1e-9 at a quarter, half, three
//    quarters and a whole turn. A solver that skipped the rotation would keep
//    sigma_0 (a quarter turn moves the components by more than 1);
//  - the angle converges to the exact omega t at second order in dt (the
//    phase error of the Cayley transform, (omega dt)^3 / 12 per step).
// In plane strain (1 y layer) and in 3D (3 y layers).
// And the closed forms of the stress kernel (stress_update.hh) against the
// matrix algebra they replace: the Cayley increment against Eigen's
// (I - A)^-1 (I + A) to 1e-15, and the symmetric-component elastic trial
// against Q sigma Q^T + the elastic increment and the Eigen shear rate.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "model/continuum/yield_law.hh"
#include "scenes.hh"

namespace granflow {
namespace {

/// Rotation by angle theta about the y axis in the sense of the block's spin
/// W = omega K (K = skew part of the unit spin's velocity gradient):
/// Q = I + sin(theta) K + (1 - cos(theta)) K^2 (Rodrigues).
Eigen::Matrix3d spin_rotation(const Eigen::Matrix3d& K, double theta) {
  return Eigen::Matrix3d::Identity() + std::sin(theta) * K + (1 - std::cos(theta)) * K * K;
}

const double kOmega = 0.3;  ///< spin of the block, 1 / tau

/// The unit spin K: skew part of grad u / omega for u = omega (z - z_c, 0, -(x - x_c)).
Eigen::Matrix3d unit_spin() {
  Eigen::Matrix3d L = Eigen::Matrix3d::Zero();
  L(0, 2) = 1.0;   // du_x / dz
  L(2, 0) = -1.0;  // du_z / dx
  return 0.5 * (L - L.transpose());
}

Eigen::Matrix3d prestress() {
  Eigen::Matrix3d sigma;
  sigma << -10, 0.7, 1.5,  //
      0.7, -8, -0.4,       //
      1.5, -0.4, -6;
  return sigma;
}

/// A solver on a 4 x 4 cell patch with uniform stress sigma_0 and the rigid spin.
struct SpinningBlock {
  explicit SpinningBlock(int y_layers) : scene(test::patch(4, 4, 1.0, y_layers)), solver(scene) {
    test::set_uniform_stress(solver, prestress());
    const double xc = 2.0, zc = 2.0;
    test::set_node_velocity(solver, [&](double x, double, double z) {
      return Eigen::Vector3d(kOmega * (z - zc), 0, -kOmega * (x - xc));
    });
  }
  /// Largest component difference over all cells from `expected`.
  double worst_difference(const Eigen::Matrix3d& expected) const {
    double worst = 0;
    for (size_t c = 0; c < solver.grid().cells(); ++c)
      worst = std::max(worst, (stress_matrix(solver.stress(), c) - expected).cwiseAbs().maxCoeff());
    return worst;
  }
  Scene scene;
  ContinuumSolver solver;
};

void check_components(int y_layers) {
  SpinningBlock block(y_layers);
  const int steps_per_turn = 400;
  const double dt = 2 * M_PI / kOmega / steps_per_turn;
  block.solver.state().dt = dt;
  const double angle_per_step = 2 * std::atan(0.5 * kOmega * dt);
  const Eigen::Matrix3d sigma0 = prestress(), K = unit_spin();
  for (int quarter = 1; quarter <= 4; ++quarter) {
    for (int n = 0; n < steps_per_turn / 4; ++n) block.solver.update_stress(false);
    const int steps = quarter * steps_per_turn / 4;
    const Eigen::Matrix3d Q = spin_rotation(K, steps * angle_per_step);
    const Eigen::Matrix3d expected = Q * sigma0 * Q.transpose();
    const double worst = block.worst_difference(expected);
    std::printf("ny %d, %d/4 turn: max |sigma - Q sigma_0 Q^T| = %.3g (moved %.3g from sigma_0)\n", y_layers,
                quarter, worst, (expected - sigma0).cwiseAbs().maxCoeff());
    EXPECT_LT(worst, 1e-9) << quarter << "/4 turn";
    // The expected tensor differs from the unrotated one, so keeping sigma_0 fails above.
    if (quarter < 4) {
      EXPECT_GT((expected - sigma0).cwiseAbs().maxCoeff(), 1.0);
    }
  }
  // Invariants after the turn (the former form of this test; implied by the above).
  const Eigen::Matrix3d m = stress_matrix(block.solver.stress(), 0);
  EXPECT_NEAR(pressure(m) / pressure(sigma0), 1.0, 1e-9);
  EXPECT_NEAR(shear_stress(m) / shear_stress(sigma0), 1.0, 1e-9);
}

/// The error against the exact rotation by omega t after a quarter turn, for a step count.
double quarter_turn_error(int steps) {
  SpinningBlock block(1);
  const double t = 0.5 * M_PI / kOmega;
  block.solver.state().dt = t / steps;
  for (int n = 0; n < steps; ++n) block.solver.update_stress(false);
  const Eigen::Matrix3d Q = spin_rotation(unit_spin(), kOmega * t);
  return block.worst_difference(Q * prestress() * Q.transpose());
}

TEST(Objectivity, SolverRotatesStressComponentsPlaneStrain) { check_components(1); }
TEST(Objectivity, SolverRotatesStressComponents3D) { check_components(3); }

TEST(Objectivity, RotationConvergesAtSecondOrder) {
  const double coarse = quarter_turn_error(50), fine = quarter_turn_error(100), finer = quarter_turn_error(200);
  const double order1 = std::log2(coarse / fine), order2 = std::log2(fine / finer);
  std::printf("quarter turn against exp(W t): errors %.3g %.3g %.3g (50/100/200 steps), orders %.3f %.3f\n", coarse,
              fine, finer, order1, order2);
  EXPECT_NEAR(order1, 2.0, 0.05);
  EXPECT_NEAR(order2, 2.0, 0.05);
  EXPECT_LT(finer, 1e-3);
}

/// Random velocity gradients, some with large spins (|dt W / 2| up to ~1).
std::vector<Eigen::Matrix3d> random_gradients(int count, double scale) {
  std::mt19937_64 rng(20261217);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<Eigen::Matrix3d> out;
  for (int n = 0; n < count; ++n) {
    Eigen::Matrix3d L;
    for (int q = 0; q < 9; ++q) L(q / 3, q % 3) = scale * (n % 4 == 0 ? 30.0 : 1.0) * uniform(rng);
    out.push_back(L);
  }
  return out;
}

TEST(Objectivity, ClosedFormRotationEqualsTheInverse) {
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  double worst = 0, worst_orthogonality = 0;
  for (const Eigen::Matrix3d& L : random_gradients(2000, 1.0))
    for (double dt : {1e-3, 0.0131, 0.07}) {
      const Eigen::Matrix3d W = 0.5 * (L - L.transpose());
      const Eigen::Matrix3d inverse_form = (I - 0.5 * dt * W).inverse() * (I + 0.5 * dt * W);
      const Eigen::Matrix3d Q = hughes_winget_rotation(L, dt);
      worst = std::max(worst, (Q - inverse_form).cwiseAbs().maxCoeff());
      worst_orthogonality = std::max(worst_orthogonality, (Q * Q.transpose() - I).cwiseAbs().maxCoeff());
    }
  std::printf("closed-form Q against the inverse: %.3g; |Q Q^T - I| %.3g\n", worst, worst_orthogonality);
  EXPECT_LE(worst, 1e-15);
  EXPECT_LE(worst_orthogonality, 1e-15);
}

TEST(Objectivity, SymmetricElasticTrialEqualsTheMatrixForm) {
  const ElasticModuli moduli{2000.0, 1000.0};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(-50.0, 50.0);
  double worst_stress = 0, worst_rate = 0;
  for (const Eigen::Matrix3d& L : random_gradients(1000, 0.5)) {
    SymTensor s;
    for (double& v : s) v = uniform(rng);
    Eigen::Matrix3d sigma;
    sigma << s[0], s[5], s[4], s[5], s[1], s[3], s[4], s[3], s[2];
    const double dt = 0.0131;
    double l[9];
    for (int q = 0; q < 9; ++q) l[q] = L(q / 3, q % 3);
    const ElasticTrial e = elastic_trial(s, l, dt, moduli);
    const Eigen::Matrix3d rotated = rotate_objectively(sigma, L, dt), trial = rotated + elastic_increment(L, dt, moduli);
    const int row[6] = {0, 1, 2, 1, 0, 0}, col[6] = {0, 1, 2, 2, 2, 1};
    for (int q = 0; q < 6; ++q) {
      worst_stress = std::max(worst_stress, std::abs(e.rotated[q] - rotated(row[q], col[q])) / 50.0);
      worst_stress = std::max(worst_stress, std::abs(e.trial[q] - trial(row[q], col[q])) / 50.0);
    }
    worst_rate = std::max(worst_rate, std::abs(shear_rate(l) - shear_rate(L)) / shear_rate(L));
  }
  std::printf("symmetric trial against the matrix form: stress %.3g (relative to 50), shear rate %.3g\n", worst_stress,
              worst_rate);
  EXPECT_LE(worst_stress, 1e-14);
  EXPECT_LE(worst_rate, 1e-14);
}

}  // namespace
}  // namespace granflow
