#include "model/continuum/dilatancy.hh"

#include <algorithm>
#include <cmath>

namespace granflow {

double inertial_number(double shear_rate, double pressure) { return shear_rate / std::sqrt(pressure / kSolidDensity); }

double equilibrium_packing(const DilatancyParams& law, double inertial) { return law.phi_c - law.a_phi * inertial; }

double dilatancy(const DilatancyParams& law, double phi, double inertial) {
  return law.k * (phi - equilibrium_packing(law, inertial));
}

double dilated_pressure(const DilatancyParams& law, double p_trial, double phi, double plastic_shear_rate,
                        double bulk_modulus, double dt) {
  // p = p_tr + c0 + c1 / sqrt(p) with c0 = K dt K_dil (phi - phi_c) gdp and
  // c1 = K dt K_dil a_phi gdp^2 sqrt(rho_s) >= 0 (the a_phi I part). In s = sqrt(p):
  // f(s) = s^3 - (p_tr + c0) s - c1 = 0, one positive root for c1 > 0 (f(0) < 0,
  // f convex on s > 0), found by Newton from s0 = sqrt(max(A, 0)) + c1^(1/3),
  // where f(s0) >= 0, so the iterates fall monotonically onto it.
  const double scale = bulk_modulus * dt * law.k * plastic_shear_rate;
  const double a = p_trial + scale * (phi - law.phi_c);
  const double c1 = scale * law.a_phi * plastic_shear_rate * std::sqrt(kSolidDensity);
  if (!(c1 > 0)) return std::max(a, 0.0);
  double s = std::sqrt(std::max(a, 0.0)) + std::cbrt(c1);
  for (int n = 0; n < 60; ++n) {
    const double f = s * s * s - a * s - c1, step = f / (3 * s * s - a);
    s -= step;
    if (!(step > 1e-15 * s)) break;
  }
  return s * s;
}

}  // namespace granflow
