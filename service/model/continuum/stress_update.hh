// Objective hypoelastic stress update at one point (DESIGN.md §3):
//   dsigma/dt - (W sigma - sigma W) = lambda tr(D) I + 2 G D,   lambda = K - 2G/3,
// with D, W the symmetric and skew parts of the velocity gradient L. The
// rotation is the Hughes-Winget increment Q = (I - dt W/2)^-1 (I + dt W/2),
// exactly orthogonal, so a rigid rotation leaves every stress invariant unchanged.
#pragma once

#include <Eigen/Core>

namespace granflow {

/// Isotropic elastic moduli, m g / d^2.
struct ElasticModuli {
  double bulk = 0;   ///< K
  double shear = 0;  ///< G
  double lambda() const { return bulk - 2.0 * shear / 3.0; }
  /// P-wave modulus K + 4G/3.
  double p_wave() const { return bulk + 4.0 * shear / 3.0; }
};

/// sigma rotated by the Hughes-Winget increment of W = skew(L) over dt.
Eigen::Matrix3d rotate_objectively(const Eigen::Matrix3d& sigma, const Eigen::Matrix3d& L, double dt);

/// The elastic stress increment dt (lambda tr(D) I + 2 G D), D = sym(L).
Eigen::Matrix3d elastic_increment(const Eigen::Matrix3d& L, double dt, const ElasticModuli& moduli);

/// Shear rate gamma_dot = sqrt(2 D':D') of the deviatoric strain rate, 1/tau.
double shear_rate(const Eigen::Matrix3d& L);

}  // namespace granflow
