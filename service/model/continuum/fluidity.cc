#include "model/continuum/fluidity.hh"

#include <algorithm>
#include <cmath>

namespace granflow {

LocalFluidity local_fluidity(const NonlocalParams& law, double mu_trial, double mu_s, double pressure,
                             double shear_modulus, double dt) {
  LocalFluidity out;
  out.mu = mu_trial;
  // Grain diameter d = 1 and rho_s = 6/pi (DEM units): sqrt(p / (rho_s d^2)) is the inertial rate.
  const double inertial_rate = std::sqrt(pressure / kSolidDensity);
  if (mu_trial > mu_s) {
    const double c = shear_modulus * dt * inertial_rate / (law.b * pressure);
    if (law.delta_mu <= 0) {
      out.mu = (mu_trial + c * mu_s) / (1.0 + c);
      out.g_loc = inertial_rate * (out.mu - mu_s) / (law.b * out.mu);
    } else {
      // Saturating law: x = mu - mu_s solves x = t - c D x / (D - x) (t = mu_tr - mu_s,
      // D = delta_mu), i.e. x^2 - (t + D (1 + c)) x + t D = 0; its smaller root
      // lies in (0, min(t, D)), taken in the form that does not cancel.
      const double t = mu_trial - mu_s, D = law.delta_mu, sum = t + D * (1.0 + c);
      const double x = 2.0 * t * D / (sum + std::sqrt(std::max(sum * sum - 4.0 * t * D, 0.0)));
      out.mu = mu_s + x;
      // D - x > 0 for c > 0 (the root lies below D); kept off 0 for a vanishing step.
      out.g_loc = inertial_rate * (D / law.b) * x / (std::max(D - x, 1e-12 * D) * out.mu);
    }
  }
  out.inv_xi2 = std::max(std::abs(out.mu - mu_s) / (law.a * law.a), 1.0 / (law.xi_max * law.xi_max));
  return out;
}

void FluiditySolver::apply(const std::vector<double>& x, std::vector<double>& y) const {
  const size_t n = cell_.size();
  for (size_t m = 0; m < n; ++m) {
    const double xm = x[m];
    double v = inv_xi2_[m] * xm;
    for (unsigned e = first_[m]; e < first_[m + 1]; ++e) v += weight_[e] * (xm - x[neighbour_[e]]);
    y[m] = v;
  }
}

FluiditySolveReport FluiditySolver::solve(const Grid& g, const std::vector<char>& material,
                                          const std::vector<double>& g_loc, const std::vector<double>& inv_xi2,
                                          double tolerance, int max_iterations, std::vector<double>& fluidity) {
  const size_t cells = g.cells();
  // Compact index of every material cell (cells outside: none), then the system.
  std::vector<unsigned>& index = compact_;
  cell_.clear();
  index.assign(cells, 0);
  for (size_t c = 0; c < cells; ++c)
    if (material[c]) {
      index[c] = unsigned(cell_.size());
      cell_.push_back(c);
    } else {
      fluidity[c] = 0.0;
    }
  const size_t n = cell_.size();
  const double wx = 1.0 / (g.h * g.h), wy = 1.0 / (g.hy * g.hy);
  neighbour_.clear();
  weight_.clear();
  first_.resize(n + 1);
  for (size_t m = 0; m < n; ++m) {
    const size_t c = cell_[m];
    int i, j, k;
    g.cell_ijk(c, i, j, k);
    first_[m] = unsigned(neighbour_.size());
    auto take = [&](int ii, int jj, int kk, double w) {
      const size_t nb = g.cell(ii, jj, kk);
      if (!material[nb]) return;
      neighbour_.push_back(index[nb]);
      weight_.push_back(w);
    };
    if (i > 0) take(i - 1, j, k, wx);
    if (i + 1 < g.nx) take(i + 1, j, k, wx);
    if (k > 0) take(i, j, k - 1, wx);
    if (k + 1 < g.nz) take(i, j, k + 1, wx);
    if (g.ny > 1) {
      take(i, g.wrap_y(j - 1), k, wy);
      take(i, g.wrap_y(j + 1), k, wy);
    }
  }
  first_[n] = unsigned(neighbour_.size());
  inv_xi2_.resize(n);
  inv_diag_.resize(n);
  rhs_.resize(n);
  x_.resize(n);
  r_.resize(n);
  z_.resize(n);
  p_.resize(n);
  q_.resize(n);
  double rhs_dot = 0;
  for (size_t m = 0; m < n; ++m) {
    const size_t c = cell_[m];
    inv_xi2_[m] = inv_xi2[c];
    double d = inv_xi2[c];
    for (unsigned e = first_[m]; e < first_[m + 1]; ++e) d += weight_[e];
    inv_diag_[m] = 1.0 / d;
    rhs_[m] = inv_xi2[c] * g_loc[c];
    rhs_dot += rhs_[m] * rhs_[m];
    x_[m] = fluidity[c];
  }
  FluiditySolveReport report;
  const double rhs_norm = std::sqrt(rhs_dot);
  if (rhs_norm == 0.0) {  // the SPD system's only solution is g = 0
    std::fill(fluidity.begin(), fluidity.end(), 0.0);
    return report;
  }
  // Preconditioned conjugate gradients (Jacobi preconditioner).
  apply(x_, q_);
  double rr = 0, rz = 0;
  for (size_t m = 0; m < n; ++m) {
    r_[m] = rhs_[m] - q_[m];
    rr += r_[m] * r_[m];
  }
  double r_norm = std::sqrt(rr);
  for (size_t m = 0; m < n; ++m) {
    z_[m] = inv_diag_[m] * r_[m];
    p_[m] = z_[m];
    rz += r_[m] * z_[m];
  }
  while (r_norm > tolerance * rhs_norm && report.iterations < max_iterations) {
    apply(p_, q_);
    double pq = 0;
    for (size_t m = 0; m < n; ++m) pq += p_[m] * q_[m];
    const double alpha = rz / pq;
    rr = 0;
    double rz_next = 0;
    for (size_t m = 0; m < n; ++m) {
      x_[m] += alpha * p_[m];
      r_[m] -= alpha * q_[m];
      rr += r_[m] * r_[m];
      z_[m] = inv_diag_[m] * r_[m];
      rz_next += r_[m] * z_[m];
    }
    r_norm = std::sqrt(rr);
    ++report.iterations;
    const double beta = rz_next / rz;
    rz = rz_next;
    for (size_t m = 0; m < n; ++m) p_[m] = z_[m] + beta * p_[m];
  }
  for (size_t m = 0; m < n; ++m) fluidity[cell_[m]] = x_[m];
  report.residual = r_norm / rhs_norm;
  return report;
}

FluiditySolveReport solve_fluidity(const Grid& g, const std::vector<char>& material, const std::vector<double>& g_loc,
                                   const std::vector<double>& inv_xi2, double tolerance, int max_iterations,
                                   std::vector<double>& fluidity) {
  FluiditySolver solver;
  return solver.solve(g, material, g_loc, inv_xi2, tolerance, max_iterations, fluidity);
}

}  // namespace granflow
