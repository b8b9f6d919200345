#include "model/continuum/stress_update.hh"

#include <cmath>

namespace granflow {

Eigen::Matrix3d hughes_winget_rotation(const Eigen::Matrix3d& L, double dt) {
  double l[9], a[3], q[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) l[3 * r + c] = L(r, c);
  half_step_spin<double>(l, dt, a);
  cayley_rotation<double>(a, q);
  Eigen::Matrix3d Q;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Q(r, c) = q[3 * r + c];
  return Q;
}

Eigen::Matrix3d rotate_objectively(const Eigen::Matrix3d& sigma, const Eigen::Matrix3d& L, double dt) {
  const Eigen::Matrix3d Q = hughes_winget_rotation(L, dt);
  return Q * sigma * Q.transpose();
}

Eigen::Matrix3d elastic_increment(const Eigen::Matrix3d& L, double dt, const ElasticModuli& moduli) {
  const Eigen::Matrix3d D = 0.5 * (L + L.transpose());
  return dt * (moduli.lambda() * D.trace() * Eigen::Matrix3d::Identity() + 2.0 * moduli.shear * D);
}

double shear_rate(const Eigen::Matrix3d& L) {
  const Eigen::Matrix3d D = 0.5 * (L + L.transpose());
  const Eigen::Matrix3d Ddev = D - (D.trace() / 3.0) * Eigen::Matrix3d::Identity();
  return std::sqrt(2.0 * Ddev.cwiseProduct(Ddev).sum());
}

}  // namespace granflow
