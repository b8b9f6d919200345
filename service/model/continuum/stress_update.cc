#include "model/continuum/stress_update.hh"

#include <cmath>

namespace granflow {

namespace {

/// Q (row-major, Q[3 r + c]) of the axial vector (a0, a1, a2) of A = dt W / 2,
/// A = [[0, -a2, a1], [a2, 0, -a0], [-a1, a0, 0]]: Q = I + 2 (A + A^2) / (1 + |a|^2),
/// (A^2)_rc = a_r a_c - |a|^2 delta_rc.
void cayley(double a0, double a1, double a2, double Q[9]) {
  const double aa = a0 * a0 + a1 * a1 + a2 * a2, f = 2.0 / (1.0 + aa);
  Q[0] = 1.0 + f * (a0 * a0 - aa);
  Q[4] = 1.0 + f * (a1 * a1 - aa);
  Q[8] = 1.0 + f * (a2 * a2 - aa);
  Q[1] = f * (a0 * a1 - a2);
  Q[3] = f * (a0 * a1 + a2);
  Q[2] = f * (a0 * a2 + a1);
  Q[6] = f * (a0 * a2 - a1);
  Q[5] = f * (a1 * a2 - a0);
  Q[7] = f * (a1 * a2 + a0);
}

/// Axial vector of dt W / 2, W = (L - L^T) / 2, from L row-major: A_21 = a0, A_02 = a1, A_10 = a2.
void half_step_spin(const double L[9], double dt, double a[3]) {
  const double s = 0.25 * dt;
  a[0] = s * (L[7] - L[5]);
  a[1] = s * (L[2] - L[6]);
  a[2] = s * (L[3] - L[1]);
}

}  // namespace

Eigen::Matrix3d hughes_winget_rotation(const Eigen::Matrix3d& L, double dt) {
  double l[9], a[3], q[9];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) l[3 * r + c] = L(r, c);
  half_step_spin(l, dt, a);
  cayley(a[0], a[1], a[2], q);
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

ElasticTrial elastic_trial(const SymTensor& s, const double L[9], double dt, const ElasticModuli& moduli) {
  double a[3], Q[9];
  half_step_spin(L, dt, a);
  cayley(a[0], a[1], a[2], Q);
  // T = Q sigma (sigma symmetric: rows xx xy xz / xy yy yz / xz yz zz), then R = T Q^T (symmetric).
  const double S[9] = {s[0], s[5], s[4], s[5], s[1], s[3], s[4], s[3], s[2]};
  double T[9];
#pragma GCC unroll 3
  for (int r = 0; r < 3; ++r)
#pragma GCC unroll 3
    for (int c = 0; c < 3; ++c) T[3 * r + c] = Q[3 * r] * S[c] + Q[3 * r + 1] * S[3 + c] + Q[3 * r + 2] * S[6 + c];
  auto R = [&](int r, int c) { return T[3 * r] * Q[3 * c] + T[3 * r + 1] * Q[3 * c + 1] + T[3 * r + 2] * Q[3 * c + 2]; };
  ElasticTrial out;
  out.rotated = {R(0, 0), R(1, 1), R(2, 2), R(1, 2), R(0, 2), R(0, 1)};
  // D = sym(L); increment dt (lambda tr(D) I + 2 G D).
  const double D[6] = {L[0], L[4], L[8], 0.5 * (L[5] + L[7]), 0.5 * (L[2] + L[6]), 0.5 * (L[1] + L[3])};
  const double trace = D[0] + D[1] + D[2], two_g = 2.0 * moduli.shear, iso = moduli.lambda() * trace;
#pragma GCC unroll 6
  for (int q = 0; q < 6; ++q) out.trial[q] = out.rotated[q] + dt * ((q < 3 ? iso : 0.0) + two_g * D[q]);
  // gamma_dot = sqrt(2 D':D'), off-diagonal components counted twice.
  const double mean = trace / 3.0, d0 = D[0] - mean, d1 = D[1] - mean, d2 = D[2] - mean;
  out.shear_rate = std::sqrt(2.0 * (d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * (D[3] * D[3] + D[4] * D[4] + D[5] * D[5])));
  return out;
}

}  // namespace granflow
