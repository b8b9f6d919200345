// Objective hypoelastic stress update at one point (DESIGN.md §3):
//   dsigma/dt - (W sigma - sigma W) = lambda tr(D) I + 2 G D,   lambda = K - 2G/3,
// with D, W the symmetric and skew parts of the velocity gradient L. The
// rotation is the Hughes-Winget increment Q = (I - dt W/2)^-1 (I + dt W/2),
// exactly orthogonal, so a rigid rotation leaves every stress invariant
// unchanged. With A = dt W / 2 skew and a its axial vector, A^3 = -|a|^2 A, so
//   (I - A)^-1 = I + (A + A^2) / (1 + |a|^2)   and   Q = I + 2 (A + A^2) / (1 + |a|^2)
// (the Cayley transform in closed form; no 3x3 inverse).
#pragma once

#include <Eigen/Core>
#include <array>

namespace granflow {

/// Isotropic elastic moduli, m g / d^2.
struct ElasticModuli {
  double bulk = 0;   ///< K
  double shear = 0;  ///< G
  double lambda() const { return bulk - 2.0 * shear / 3.0; }
  /// P-wave modulus K + 4G/3.
  double p_wave() const { return bulk + 4.0 * shear / 3.0; }
};

/// A symmetric 3x3 tensor as its 6 components xx yy zz yz xz xy (the session
/// order of the stress, continuum_state.hh).
using SymTensor = std::array<double, 6>;

/// The Hughes-Winget rotation increment Q of W = skew(L) over dt, closed form (above).
Eigen::Matrix3d hughes_winget_rotation(const Eigen::Matrix3d& L, double dt);

/// sigma rotated by the Hughes-Winget increment of W = skew(L) over dt: Q sigma Q^T.
Eigen::Matrix3d rotate_objectively(const Eigen::Matrix3d& sigma, const Eigen::Matrix3d& L, double dt);

/// The elastic stress increment dt (lambda tr(D) I + 2 G D), D = sym(L).
Eigen::Matrix3d elastic_increment(const Eigen::Matrix3d& L, double dt, const ElasticModuli& moduli);

/// Shear rate gamma_dot = sqrt(2 D':D') of the deviatoric strain rate, 1/tau.
double shear_rate(const Eigen::Matrix3d& L);

/// One cell's elastic trial from its old stress and velocity gradient L
/// (L[3 a + b] = du_a/dx_b, 1/tau) over dt: what the three functions above
/// give, on symmetric components.
struct ElasticTrial {
  SymTensor rotated;  ///< Q sigma Q^T, m g / d^2
  SymTensor trial;    ///< rotated + the elastic increment, m g / d^2
  double shear_rate;  ///< gamma_dot of L, 1/tau
};
ElasticTrial elastic_trial(const SymTensor& sigma, const double L[9], double dt, const ElasticModuli& moduli);

}  // namespace granflow
