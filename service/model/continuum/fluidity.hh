// Nonlocal granular fluidity (Kamrin & Koval, PRL 2012; Henann & Kamrin,
// PNAS 2013): the fluidity g = gamma_dot_p / mu (1/tau per unit friction) at
// cell centres obeys
//
//   g - xi^2 lap g = g_loc,
//   g_loc = sqrt(p / (rho_s d^2)) (mu - mu_s) / (b mu)  for mu > mu_s, else 0,
//           (by default its saturating form, nonlocal.delta_mu: scene.hh)
//   xi    = A d / sqrt(|mu - mu_s|), capped at xi_max,
//
// with dg/dn = 0 wherever the material ends (walls, base, orifice, free
// surface, plate, disconnected cells). The stress update then scales the
// trial deviator by p / (p + G dt g) (the papers' implicit update; stress
// phase, continuum_solver.cc).
//
// Discretised on the cells of the material with the 5-point (7-point in 3D)
// Laplacian, a neighbour outside the material contributing no flux, and
// divided by xi^2 so the system is symmetric positive definite:
//
//   (1/xi_c^2) g_c - sum_{n in material} (g_n - g_c) / h_cn^2 = g_loc_c / xi_c^2,
//
// solved by Jacobi-preconditioned conjugate gradients warm-started from the
// last step's g, serially in a fixed order (same bits every run).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "model/double_pair.hh"
#include "model/grid.hh"
#include "model/scene.hh"

namespace granflow {

/// The local part of the nonlocal update at one cell, from the elastic trial
/// (Real = double; DoublePair: two cells, one per lane, double_pair.hh).
template <class Real>
struct LocalFluidityOf {
  Real mu{};       ///< friction after the implicit local update, tau_bar / p
  Real g_loc{};    ///< local fluidity at that friction, 1/tau
  Real inv_xi2{};  ///< 1 / xi^2 at that friction, 1/d^2 (at least 1 / xi_max^2)
};
using LocalFluidity = LocalFluidityOf<double>;

/// The implicit local update (xi -> 0): tau = tau_tr - G dt g_loc(mu) mu with
/// mu = tau / p, solved for mu; linear in mu since g_loc mu is:
///   mu = (mu_tr + c mu_s) / (1 + c),  c = G dt / (b d sqrt(p rho_s))   (mu_tr > mu_s),
/// mu = mu_tr below mu_s. With law.delta_mu > 0 the saturating law (scene.hh),
/// g_loc = sqrt(p / rho_s) (D / b) (mu - mu_s) / ((D - mu + mu_s) mu), D = delta_mu,
/// and mu - mu_s the smaller root of a quadratic, below D. Then g_loc(mu) and
/// xi(mu). p > 0, in m g / d^2. On a DoublePair each lane is its cell's scalar
/// update (a lane below mu_s takes mu_tr and g_loc = 0, whatever the other does).
template <class Real>
LocalFluidityOf<Real> local_fluidity(const NonlocalParams& law, Real mu_trial, Real mu_s, Real pressure,
                                     double shear_modulus, double dt);

/// Outcome of one fluidity solve.
struct FluiditySolveReport {
  int iterations = 0;     ///< CG iterations taken
  double residual = 0;    ///< final |r| / |rhs| (0 when the right-hand side is 0)
};

/// Solves the screened Poisson problem above: the system of the material
/// cells, held compactly (the material cells in cell order, each with its
/// material neighbours in the order -x, +x, -z, +z, -y, +y), and the CG
/// vectors, reused from step to step so a solve allocates nothing once the
/// material has reached its largest extent. The neighbour lists and weights
/// depend on the material mask only: they are rebuilt when the mask (or the
/// grid) differs from the last solve's, which at rest and in steady flow is
/// rare. Same bits as a solve over all cells: the sums visit the material
/// cells in cell order, and the cells outside contribute exact zeros.
class FluiditySolver {
 public:
  /// Solves on the cells with material[c] != 0; `fluidity` holds the warm
  /// start on entry and the solution on return (cells outside the material
  /// are set to 0). Stops at relative residual `tolerance` or after
  /// `max_iterations`.
  FluiditySolveReport solve(const Grid& grid, const std::vector<char>& material, const std::vector<double>& g_loc,
                            const std::vector<double>& inv_xi2, double tolerance, int max_iterations,
                            std::vector<double>& fluidity);

  /// Times the neighbour lists were built (the mask changed), since construction.
  long system_builds() const { return builds_; }

 private:
  /// The compact cells, their neighbour lists and weights for `material` on `grid`.
  void build_system(const Grid& grid, const std::vector<char>& material);
  /// y = A x over the material cells (compact indices); returns x.y summed in cell order.
  double apply(const std::vector<double>& x, std::vector<double>& y) const;

  Grid grid_;                         ///< the grid of the built system
  std::vector<char> material_;        ///< per grid cell: the mask the system was built for
  long builds_ = 0;                   ///< build_system() calls
  std::vector<unsigned> compact_;     ///< per grid cell: its compact index (material cells)
  std::vector<size_t> cell_;          ///< grid cell of each material cell
  std::vector<unsigned> first_;       ///< neighbours of material cell m: first_[m] .. first_[m + 1]
  std::vector<unsigned> neighbour_;   ///< compact index of a material neighbour
  std::vector<double> weight_;        ///< its weight 1 / h^2, 1/d^2
  std::vector<double> inv_xi2_;       ///< 1 / xi^2 of each material cell, 1/d^2
  std::vector<double> inv_diag_, rhs_, x_, r_, z_, p_, q_;  ///< per material cell
};

/// FluiditySolver::solve with a solver of its own (tests, one-off solves).
FluiditySolveReport solve_fluidity(const Grid& grid, const std::vector<char>& material,
                                   const std::vector<double>& g_loc, const std::vector<double>& inv_xi2,
                                   double tolerance, int max_iterations, std::vector<double>& fluidity);

// ---- definitions: inline, local_fluidity runs once per cell per step ----

template <class Real>
inline LocalFluidityOf<Real> local_fluidity(const NonlocalParams& law, Real mu_trial, Real mu_s, Real pressure,
                                            double shear_modulus, double dt) {
  LocalFluidityOf<Real> out;
  out.mu = mu_trial;
  const auto flowing = mu_trial > mu_s;  // a bool, or a LaneMask
  if (any_lane(flowing)) {
    // Grain diameter d = 1 and rho_s = 6/pi (DEM units): sqrt(p / (rho_s d^2)) is the inertial rate.
    const Real inertial_rate = sqrt_of(pressure / kSolidDensity);
    const Real c = shear_modulus * dt * inertial_rate / (law.b * pressure);
    Real mu, g_loc;
    if (law.delta_mu <= 0) {
      mu = (mu_trial + c * mu_s) / (1.0 + c);
      g_loc = inertial_rate * (mu - mu_s) / (law.b * mu);
    } else {
      // Saturating law: x = mu - mu_s solves x = t - c D x / (D - x) (t = mu_tr - mu_s,
      // D = delta_mu), i.e. x^2 - (t + D (1 + c)) x + t D = 0; its smaller root
      // lies in (0, min(t, D)), taken in the form that does not cancel.
      const double D = law.delta_mu;
      const Real t = mu_trial - mu_s, sum = t + D * (1.0 + c);
      const Real x = 2.0 * t * D / (sum + sqrt_of(max_of(sum * sum - 4.0 * t * D, splat<Real>(0.0))));
      mu = mu_s + x;
      // D - x > 0 for c > 0 (the root lies below D); kept off 0 for a vanishing step.
      g_loc = inertial_rate * (D / law.b) * x / (max_of(D - x, splat<Real>(1e-12 * D)) * mu);
    }
    out.mu = flowing ? mu : out.mu;
    out.g_loc = flowing ? g_loc : out.g_loc;
  }
  out.inv_xi2 = max_of(abs_of(out.mu - mu_s) / (law.a * law.a), splat<Real>(1.0 / (law.xi_max * law.xi_max)));
  return out;
}

}  // namespace granflow
