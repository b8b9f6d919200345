#include "discrete_operators.hh"

namespace granflow {

std::array<size_t, 8> cell_corners(const Grid& g, int i, int j, int k) {
  std::array<size_t, 8> n{};
  for (int corner = 0; corner < 8; ++corner) {
    const int a = corner & 1, b = (corner >> 1) & 1, c = (corner >> 2) & 1;
    n[corner] = g.node(i + a, j + b, k + c);
  }
  return n;
}

Eigen::Vector3d corner_weight(const Grid& g, int corner) {
  const int a = corner & 1, b = (corner >> 1) & 1, c = (corner >> 2) & 1;
  return {(2 * a - 1) / (4.0 * g.h), (2 * b - 1) / (4.0 * g.hy), (2 * c - 1) / (4.0 * g.h)};
}

Eigen::Matrix3d velocity_gradient(const Grid& g, const std::vector<double>& velocity, int i, int j, int k) {
  const auto n = cell_corners(g, i, j, k);
  Eigen::Matrix3d L = Eigen::Matrix3d::Zero();
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d u(velocity[3 * n[corner]], velocity[3 * n[corner] + 1], velocity[3 * n[corner] + 2]);
    L += u * corner_weight(g, corner).transpose();
  }
  return L;
}

Eigen::Vector3d cell_centre_velocity(const Grid& g, const std::vector<double>& velocity, int i, int j, int k) {
  const auto n = cell_corners(g, i, j, k);
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  for (size_t node : n) u += Eigen::Vector3d(velocity[3 * node], velocity[3 * node + 1], velocity[3 * node + 2]);
  return u / 8.0;
}

Eigen::Matrix3d stress_matrix(const std::vector<double>& stress, size_t cell) {
  const double* s = &stress[6 * cell];
  Eigen::Matrix3d m;
  m << s[0], s[5], s[4],  //
      s[5], s[1], s[3],   //
      s[4], s[3], s[2];
  return m;
}

void store_stress(std::vector<double>& stress, size_t cell, const Eigen::Matrix3d& m) {
  double* s = &stress[6 * cell];
  s[0] = m(0, 0);
  s[1] = m(1, 1);
  s[2] = m(2, 2);
  s[3] = 0.5 * (m(1, 2) + m(2, 1));
  s[4] = 0.5 * (m(0, 2) + m(2, 0));
  s[5] = 0.5 * (m(0, 1) + m(1, 0));
}

void add_internal_force(const Grid& g, const Eigen::Matrix3d& sigma, double volume, int i, int j, int k,
                        std::vector<double>& force) {
  for (int corner = 0; corner < 8; ++corner) {
    const int a = corner & 1, b = (corner >> 1) & 1, c = (corner >> 2) & 1;
    const int kn = k + c;
    if (kn < 0 || kn > g.nz) continue;
    const size_t n = g.node(i + a, j + b, kn);
    const Eigen::Vector3d f = -volume * (sigma * corner_weight(g, corner));
    force[3 * n] += f.x();
    force[3 * n + 1] += f.y();
    force[3 * n + 2] += f.z();
  }
}

}  // namespace granflow
