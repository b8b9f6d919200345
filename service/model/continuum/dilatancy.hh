// Dilatancy: plastic volume change of sheared granular material (issue 12
// item 2). With plastic shear rate gamma_dot_p (g mu under the nonlocal
// rheology) the plastic rate of volume change is
//
//   tr Dp = beta gamma_dot_p,   beta = K_dil (phi - phi_eq(I)),
//   phi_eq(I) = phi_c - a_phi I,   I = gamma_dot_p d / sqrt(p / rho_s)
//
// (Roux & Radjai 1998; Pailha & Pouliquen 2009; the linear phi(I) of
// Forterre & Pouliquen 2008): denser than phi_eq it expands (beta > 0), looser
// it compacts, and at phi = phi_eq it flows at constant volume. In a drained
// steady shear the continuity equation d phi / dt = -phi tr D = -phi beta
// gamma_dot_p then relaxes 1/phi to 1/phi_eq exponentially at the rate
// K_dil phi_eq gamma_dot_p.
//
// How it fits mu_y(phi) = mu_0 + beta_y (phi - phi_0) (yield_law.hh): the
// static friction mu_s = mu_y(phi) of material flowing at phi_eq(I) is
// mu_c - beta_y a_phi I with the critical friction mu_c = mu_y(phi_c), so
// the steady friction is mu_c + (b - beta_y a_phi) I: it rises with I only
// for a_phi < b / beta_y. Taylor's energy balance (mu = mu_c + beta at I -> 0)
// ties K_dil to beta_y.
//
// The stress update (continuum_solver.cc, plastic_update): elastic
// sigma_dot = K tr(D - Dp) I + ..., so with the shear part done the pressure
// is p = p_tr + K dt beta gamma_dot_p (compression positive: a dense cell
// sheared at fixed volume presses outwards, and that pressure opens the
// velocity field until the expansion carries the plastic dilation), taken
// implicitly in p through I(p).
#pragma once

#include "model/scene.hh"

namespace granflow {

/// Inertial number I = gamma_dot d / sqrt(p / rho_s) with d = 1; gamma_dot in
/// 1/tau, p > 0 in m g / d^2.
double inertial_number(double shear_rate, double pressure);

/// phi_eq(I) = phi_c - a_phi I: the packing of steady flow at inertial number I.
double equilibrium_packing(const DilatancyParams& law, double inertial);

/// beta = K_dil (phi - phi_eq(I)): plastic volume change per unit plastic shear.
double dilatancy(const DilatancyParams& law, double phi, double inertial);

/// The pressure after the plastic volume change of one step, implicit in p:
///   p = p_tr + K dt K_dil (phi - phi_eq(I(gamma_dot_p, p))) gamma_dot_p,
/// the one root p > 0 (p_tr + the phi_c part clamped at 0 when a_phi I adds
/// nothing). p_trial in m g / d^2, plastic_shear_rate >= 0 in 1/tau, K in
/// m g / d^2, dt in tau.
double dilated_pressure(const DilatancyParams& law, double p_trial, double phi, double plastic_shear_rate,
                        double bulk_modulus, double dt);

}  // namespace granflow
