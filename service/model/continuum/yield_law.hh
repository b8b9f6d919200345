// YieldLaw: Drucker-Prager plasticity with a packing-fraction dependent
// friction (DESIGN.md §3) and the optional mu(I) rate dependence (Jop et al.).
//
//   p = -tr(sigma)/3,   s = sigma + p I,   tau_bar = sqrt(s:s / 2)
//   mu_y(phi) = clamp(mu_0 + beta (phi - phi_0), mu_min, mu_max)
//   mu(I)     = mu_y + (mu_2 - mu_y) / (I_0 / I + 1),  I = gamma_dot d / sqrt(p / rho_s)
//
// Stress is Cauchy, tensile positive, m g / d^2.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "model/continuum/stress_update.hh"
#include "model/double_pair.hh"
#include "model/scene.hh"

namespace granflow {

/// What return_to_yield() did to one cell's stress.
enum class YieldOutcome {
  elastic,      ///< inside the yield surface: unchanged
  plastic,      ///< deviator scaled back onto the yield surface
  disconnected  ///< p <= 0 or phi < phi_sep: stress set to zero (no tension)
};

class YieldLaw {
 public:
  explicit YieldLaw(const YieldParams& params) : params_(params) {}

  /// Friction coefficient at yield for packing fraction phi, rate-independent part.
  double mu_y(double phi) const;

  /// Friction coefficient at yield including mu(I) when enabled; shear_rate is
  /// gamma_dot = sqrt(2 D':D') in 1/tau, pressure p in m g / d^2.
  double mu(double phi, double shear_rate, double pressure) const;

  /// Radial return of sigma onto the yield surface, in place (see YieldOutcome).
  YieldOutcome return_to_yield(Eigen::Matrix3d& sigma, double phi, double shear_rate) const;
  /// The same on symmetric components (xx yy zz yz xz xy).
  YieldOutcome return_to_yield(SymTensor& sigma, double phi, double shear_rate) const;

  const YieldParams& params() const { return params_; }

 private:
  YieldParams params_;
};

/// Pressure p = -tr(sigma)/3 (compression positive).
double pressure(const Eigen::Matrix3d& sigma);
/// Shear stress magnitude tau_bar = sqrt(s:s / 2) of the deviator s.
double shear_stress(const Eigen::Matrix3d& sigma);
/// p and tau_bar of symmetric components (xx yy zz yz xz xy).
double pressure(const SymTensor& sigma);
double shear_stress(const SymTensor& sigma);
/// The same on any number type Real (double, or DoublePair for two cells at
/// once: double_pair.hh), s the 6 components.
template <class Real>
Real pressure_of(const Real s[6]);
template <class Real>
Real shear_stress_of(const Real s[6]);
/// The deviator of sigma scaled by `scale`, its pressure p = pressure(sigma)
/// kept: sigma -> scale (sigma + p I) - p I (a radial return, the fluidity's update).
void scale_deviator(SymTensor& sigma, double p, double scale);

// ---- definitions: inline, these run once per cell per step ----

inline double YieldLaw::mu_y(double phi) const {
  return std::clamp(params_.mu_0 + params_.beta * (phi - params_.phi_0), params_.mu_min, params_.mu_max);
}

template <class Real>
inline Real pressure_of(const Real s[6]) {
  return -(s[0] + s[1] + s[2]) / 3.0;
}

template <class Real>
inline Real shear_stress_of(const Real s[6]) {
  const Real p = pressure_of(s), d0 = s[0] + p, d1 = s[1] + p, d2 = s[2] + p;
  return sqrt_of(0.5 * (d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5])));
}

inline double pressure(const SymTensor& s) { return pressure_of(s.data()); }
inline double shear_stress(const SymTensor& s) { return shear_stress_of(s.data()); }

inline void scale_deviator(SymTensor& sigma, double p, double scale) {
  for (int q = 0; q < 3; ++q) sigma[q] = (sigma[q] + p) * scale - p;
  for (int q = 3; q < 6; ++q) sigma[q] *= scale;
}

}  // namespace granflow
