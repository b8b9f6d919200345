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
#include <cmath>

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

/// Shear rate gamma_dot = sqrt(2 D':D') of L row-major (L[3 a + b] = du_a/dx_b), 1/tau.
double shear_rate(const double L[9]);

/// One cell's elastic trial from its old stress and velocity gradient L
/// (L[3 a + b] = du_a/dx_b, 1/tau) over dt: what rotate_objectively and
/// elastic_increment give, on symmetric components. (The shear rate of L, which
/// only the rate-dependent yield law needs, is shear_rate(L).)
struct ElasticTrial {
  SymTensor rotated;  ///< Q sigma Q^T, m g / d^2
  SymTensor trial;    ///< rotated + the elastic increment, m g / d^2
};
ElasticTrial elastic_trial(const SymTensor& sigma, const double L[9], double dt, const ElasticModuli& moduli);

/// elastic_trial in its parts, on any number type Real with lane-wise + - * /
/// (double, or DoublePair for two cells at once: double_pair.hh): the same
/// operations in the same order, so each lane has the bits of the scalar trial
/// of its cell. The two parts can run in separate loops (the rotation's
/// divisions in one, the long products in the other).
///   rotation_and_strain_rate_of: Q of L over dt (row-major) and D = sym(L) (xx yy zz yz xz xy);
///   elastic_trial_of: from the old stress s (xx yy zz yz xz xy), Q and D, the
///   rotated stress Q s Q^T and the trial rotated + dt (lambda tr(D) I + 2 G D).
template <class Real>
void rotation_and_strain_rate_of(const Real L[9], double dt, Real Q[9], Real D[6]);
template <class Real>
void elastic_trial_of(const Real s[6], const Real Q[9], const Real D[6], double dt, const ElasticModuli& moduli,
                      Real rotated[6], Real trial[6]);

/// Axial vector a of A = dt W / 2, W = (L - L^T) / 2, from L row-major:
/// A = [[0, -a2, a1], [a2, 0, -a0], [-a1, a0, 0]], so A_21 = a0, A_02 = a1, A_10 = a2.
template <class Real>
void half_step_spin(const Real L[9], double dt, Real a[3]);
/// Q (row-major, Q[3 r + c]) of the axial vector a of A = dt W / 2:
/// Q = I + 2 (A + A^2) / (1 + |a|^2), (A^2)_rc = a_r a_c - |a|^2 delta_rc.
template <class Real>
void cayley_rotation(const Real a[3], Real Q[9]);

// ---- definitions: inline, these run once per cell per step ----

template <class Real>
inline void half_step_spin(const Real L[9], double dt, Real a[3]) {
  const double s = 0.25 * dt;
  a[0] = s * (L[7] - L[5]);
  a[1] = s * (L[2] - L[6]);
  a[2] = s * (L[3] - L[1]);
}

template <class Real>
inline void cayley_rotation(const Real a[3], Real Q[9]) {
  const Real a0 = a[0], a1 = a[1], a2 = a[2];
  const Real aa = a0 * a0 + a1 * a1 + a2 * a2, f = 2.0 / (1.0 + aa);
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

template <class Real>
[[gnu::always_inline]] inline void rotation_and_strain_rate_of(const Real L[9], double dt, Real Q[9], Real D[6]) {
  Real a[3];
  half_step_spin(L, dt, a);
  cayley_rotation(a, Q);
  D[0] = L[0];
  D[1] = L[4];
  D[2] = L[8];
  D[3] = 0.5 * (L[5] + L[7]);
  D[4] = 0.5 * (L[2] + L[6]);
  D[5] = 0.5 * (L[1] + L[3]);
}

template <class Real>
[[gnu::always_inline]] inline void elastic_trial_of(const Real s[6], const Real Q[9], const Real D[6], double dt,
                                                   const ElasticModuli& moduli, Real rotated[6], Real trial[6]) {
  // T = Q sigma (sigma symmetric: rows xx xy xz / xy yy yz / xz yz zz), then R = T Q^T (symmetric).
  const Real S[9] = {s[0], s[5], s[4], s[5], s[1], s[3], s[4], s[3], s[2]};
  Real T[9];
#pragma GCC unroll 3
  for (int r = 0; r < 3; ++r)
#pragma GCC unroll 3
    for (int c = 0; c < 3; ++c) T[3 * r + c] = Q[3 * r] * S[c] + Q[3 * r + 1] * S[3 + c] + Q[3 * r + 2] * S[6 + c];
  auto R = [&](int r, int c) {
    return T[3 * r] * Q[3 * c] + T[3 * r + 1] * Q[3 * c + 1] + T[3 * r + 2] * Q[3 * c + 2];
  };
  rotated[0] = R(0, 0);
  rotated[1] = R(1, 1);
  rotated[2] = R(2, 2);
  rotated[3] = R(1, 2);
  rotated[4] = R(0, 2);
  rotated[5] = R(0, 1);
  // Increment dt (lambda tr(D) I + 2 G D): the normal components take
  // iso + 2 G D, the shear ones 0 + 2 G D (the same sum, so the same zeros).
  const Real trace = D[0] + D[1] + D[2];
  const double two_g = 2.0 * moduli.shear;
  const Real iso = moduli.lambda() * trace;
#pragma GCC unroll 3
  for (int q = 0; q < 3; ++q) trial[q] = rotated[q] + dt * (iso + two_g * D[q]);
#pragma GCC unroll 3
  for (int q = 3; q < 6; ++q) trial[q] = rotated[q] + dt * (0.0 + two_g * D[q]);
}

inline ElasticTrial elastic_trial(const SymTensor& s, const double L[9], double dt, const ElasticModuli& moduli) {
  double Q[9], D[6];
  rotation_and_strain_rate_of(L, dt, Q, D);
  ElasticTrial out;
  elastic_trial_of(s.data(), Q, D, dt, moduli, out.rotated.data(), out.trial.data());
  return out;
}

inline double shear_rate(const double L[9]) {
  const double D[6] = {L[0], L[4], L[8], 0.5 * (L[5] + L[7]), 0.5 * (L[2] + L[6]), 0.5 * (L[1] + L[3])};
  const double trace = D[0] + D[1] + D[2];
  // gamma_dot = sqrt(2 D':D'), off-diagonal components counted twice.
  const double mean = trace / 3.0, d0 = D[0] - mean, d1 = D[1] - mean, d2 = D[2] - mean;
  return std::sqrt(2.0 * (d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * (D[3] * D[3] + D[4] * D[4] + D[5] * D[5])));
}

}  // namespace granflow
