#include "model/continuum/yield_law.hh"

#include <algorithm>
#include <cmath>

namespace granflow {

double pressure(const Eigen::Matrix3d& sigma) { return -sigma.trace() / 3.0; }

double shear_stress(const Eigen::Matrix3d& sigma) {
  const Eigen::Matrix3d s = sigma + pressure(sigma) * Eigen::Matrix3d::Identity();
  return std::sqrt(0.5 * s.cwiseProduct(s).sum());
}

double YieldLaw::mu(double phi, double shear_rate, double p) const {
  const double base = mu_y(phi);
  if (!params_.rate_dependent || shear_rate <= 0.0 || p <= 0.0) return base;
  // Inertial number with d = 1: I = gamma_dot d / sqrt(p / rho_s).
  const double inertial = shear_rate / std::sqrt(p / kSolidDensity);
  const double upper = std::max(base, params_.mu_2);
  return base + (upper - base) / (params_.inertial_i0 / inertial + 1.0);
}

YieldOutcome YieldLaw::return_to_yield(Eigen::Matrix3d& sigma, double phi, double shear_rate) const {
  const double p = pressure(sigma);
  if (p <= 0.0 || phi < params_.phi_sep) {
    sigma.setZero();
    return YieldOutcome::disconnected;
  }
  const Eigen::Matrix3d identity = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d s = sigma + p * identity;
  const double tau_bar = std::sqrt(0.5 * s.cwiseProduct(s).sum());
  const double limit = mu(phi, shear_rate, p) * p;
  if (tau_bar <= limit) return YieldOutcome::elastic;
  sigma = s * (limit / tau_bar) - p * identity;
  return YieldOutcome::plastic;
}

YieldOutcome YieldLaw::return_to_yield(SymTensor& sigma, double phi, double shear_rate) const {
  const double p = pressure(sigma);
  if (p <= 0.0 || phi < params_.phi_sep) {
    sigma.fill(0.0);
    return YieldOutcome::disconnected;
  }
  const double tau_bar = shear_stress(sigma), limit = mu(phi, shear_rate, p) * p;
  if (tau_bar <= limit) return YieldOutcome::elastic;
  // Deviator scaled back: s -> s limit / tau_bar, the pressure kept.
  scale_deviator(sigma, p, limit / tau_bar);
  return YieldOutcome::plastic;
}

}  // namespace granflow
