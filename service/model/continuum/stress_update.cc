#include "model/continuum/stress_update.hh"

#include <Eigen/Dense>
#include <cmath>

namespace granflow {

Eigen::Matrix3d rotate_objectively(const Eigen::Matrix3d& sigma, const Eigen::Matrix3d& L, double dt) {
  const Eigen::Matrix3d W = 0.5 * (L - L.transpose());
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d Q = (I - 0.5 * dt * W).inverse() * (I + 0.5 * dt * W);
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
