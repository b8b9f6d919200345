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
    out.mu = (mu_trial + c * mu_s) / (1.0 + c);
    out.g_loc = inertial_rate * (out.mu - mu_s) / (law.b * out.mu);
  }
  out.inv_xi2 = std::max(std::abs(out.mu - mu_s) / (law.a * law.a), 1.0 / (law.xi_max * law.xi_max));
  return out;
}

namespace {

/// y = A x for the masked screened Laplacian (fluidity.hh), x and y over all cells.
class ScreenedLaplacian {
 public:
  ScreenedLaplacian(const Grid& g, const std::vector<char>& material, const std::vector<double>& inv_xi2)
      : g_(g), material_(material), inv_xi2_(inv_xi2), wx_(1.0 / (g.h * g.h)), wy_(1.0 / (g.hy * g.hy)) {}

  /// Calls visit(neighbour, weight) for each material neighbour of material cell (i, j, k).
  template <class Visit>
  void neighbours(int i, int j, int k, Visit visit) const {
    auto take = [&](int ii, int jj, int kk, double w) {
      const size_t n = g_.cell(ii, jj, kk);
      if (material_[n]) visit(n, w);
    };
    if (i > 0) take(i - 1, j, k, wx_);
    if (i + 1 < g_.nx) take(i + 1, j, k, wx_);
    if (k > 0) take(i, j, k - 1, wx_);
    if (k + 1 < g_.nz) take(i, j, k + 1, wx_);
    if (g_.ny > 1) {
      take(i, g_.wrap_y(j - 1), k, wy_);
      take(i, g_.wrap_y(j + 1), k, wy_);
    }
  }

  double diagonal(int i, int j, int k) const {
    double d = inv_xi2_[g_.cell(i, j, k)];
    neighbours(i, j, k, [&](size_t, double w) { d += w; });
    return d;
  }

  void apply(const std::vector<double>& x, std::vector<double>& y) const {
    for (int k = 0; k < g_.nz; ++k)
      for (int j = 0; j < g_.ny; ++j)
        for (int i = 0; i < g_.nx; ++i) {
          const size_t c = g_.cell(i, j, k);
          if (!material_[c]) {
            y[c] = 0.0;
            continue;
          }
          double v = inv_xi2_[c] * x[c];
          neighbours(i, j, k, [&](size_t n, double w) { v += w * (x[c] - x[n]); });
          y[c] = v;
        }
  }

 private:
  const Grid& g_;
  const std::vector<char>& material_;
  const std::vector<double>& inv_xi2_;
  double wx_, wy_;
};

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (size_t c = 0; c < a.size(); ++c) s += a[c] * b[c];
  return s;
}

}  // namespace

FluiditySolveReport solve_fluidity(const Grid& g, const std::vector<char>& material, const std::vector<double>& g_loc,
                                   const std::vector<double>& inv_xi2, double tolerance, int max_iterations,
                                   std::vector<double>& x) {
  const size_t cells = g.cells();
  const ScreenedLaplacian op(g, material, inv_xi2);
  std::vector<double> rhs(cells, 0.0), inv_diag(cells, 0.0);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const size_t c = g.cell(i, j, k);
        if (!material[c]) {
          x[c] = 0.0;
          continue;
        }
        rhs[c] = inv_xi2[c] * g_loc[c];
        inv_diag[c] = 1.0 / op.diagonal(i, j, k);
      }
  FluiditySolveReport report;
  const double rhs_norm = std::sqrt(dot(rhs, rhs));
  if (rhs_norm == 0.0) {  // the SPD system's only solution is g = 0
    std::fill(x.begin(), x.end(), 0.0);
    return report;
  }
  // Preconditioned conjugate gradients (Jacobi preconditioner).
  std::vector<double> r(cells), z(cells), p(cells), q(cells);
  op.apply(x, q);
  for (size_t c = 0; c < cells; ++c) r[c] = rhs[c] - q[c];
  double r_norm = std::sqrt(dot(r, r));
  for (size_t c = 0; c < cells; ++c) z[c] = inv_diag[c] * r[c];
  p = z;
  double rz = dot(r, z);
  while (r_norm > tolerance * rhs_norm && report.iterations < max_iterations) {
    op.apply(p, q);
    const double alpha = rz / dot(p, q);
    for (size_t c = 0; c < cells; ++c) {
      x[c] += alpha * p[c];
      r[c] -= alpha * q[c];
    }
    r_norm = std::sqrt(dot(r, r));
    ++report.iterations;
    for (size_t c = 0; c < cells; ++c) z[c] = inv_diag[c] * r[c];
    const double rz_next = dot(r, z);
    const double beta = rz_next / rz;
    rz = rz_next;
    for (size_t c = 0; c < cells; ++c) p[c] = z[c] + beta * p[c];
  }
  report.residual = r_norm / rhs_norm;
  return report;
}

}  // namespace granflow
