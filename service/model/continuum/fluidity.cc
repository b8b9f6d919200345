#include "model/continuum/fluidity.hh"

#include <algorithm>
#include <cmath>

#include "model/double_pair.hh"

namespace granflow {

double FluiditySolver::apply(const std::vector<double>& x_vector, std::vector<double>& y_vector) const {
  const size_t n = cell_.size();
  const double *x = x_vector.data(), *inv_xi2 = inv_xi2_.data(), *weight = weight_.data();
  const unsigned *first = first_.data(), *neighbour = neighbour_.data();
  double* y = y_vector.data();
  double dot = 0;
  // One cell: v = (1/xi^2) x_m + sum over its neighbours e (in list order) of w_e (x_m - x_e).
  auto one = [&](size_t m) {
    const double xm = x[m];
    double v = inv_xi2[m] * xm;
    for (unsigned e = first[m]; e < first[m + 1]; ++e) v += weight[e] * (xm - x[neighbour[e]]);
    y[m] = v;
    dot += xm * v;
  };
  size_t m = 0;
  for (; m + 1 < n; m += 2) {
    const unsigned e0 = first[m], e1 = first[m + 1], e2 = first[m + 2];
    if (e1 - e0 != 4 || e2 - e1 != 4) {
      one(m);
      one(m + 1);
      continue;
    }
    // Two cells inside the material (4 neighbours each, plane): the same sums, one per lane.
    const DoublePair xm = load_pair(&x[m]);
    DoublePair v = load_pair(&inv_xi2[m]) * xm;
#pragma GCC unroll 4
    for (unsigned e = 0; e < 4; ++e)
      v += make_pair_of(weight[e0 + e], weight[e1 + e]) *
           (xm - make_pair_of(x[neighbour[e0 + e]], x[neighbour[e1 + e]]));
    store_pair(&y[m], v);
    const DoublePair products = xm * v;
    dot += products[0];
    dot += products[1];
  }
  if (m < n) one(m);
  return dot;
}

namespace {
bool same_grid(const Grid& a, const Grid& b) {
  return a.nx == b.nx && a.ny == b.ny && a.nz == b.nz && a.h == b.h && a.hy == b.hy;
}
}  // namespace

void FluiditySolver::build_system(const Grid& g, const std::vector<char>& material) {
  ++builds_;
  grid_ = g;
  material_ = material;
  const size_t cells = g.cells();
  // Compact index of every material cell (cells outside: none), then the neighbour lists.
  std::vector<unsigned>& index = compact_;
  cell_.clear();
  index.assign(cells, 0);
  for (size_t c = 0; c < cells; ++c)
    if (material[c]) {
      index[c] = unsigned(cell_.size());
      cell_.push_back(c);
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
}

FluiditySolveReport FluiditySolver::solve(const Grid& g, const std::vector<char>& material,
                                          const std::vector<double>& g_loc, const std::vector<double>& inv_xi2,
                                          double tolerance, int max_iterations, std::vector<double>& fluidity) {
  if (!same_grid(g, grid_) || material != material_) build_system(g, material);
  for (size_t c = 0; c < g.cells(); ++c)
    if (!material[c]) fluidity[c] = 0.0;
  const size_t n = cell_.size();
  // The diagonal 1/xi^2 + sum of the weights, inverted two cells at a time (double_pair.hh).
  auto diagonal = [&](size_t m) {
    double d = inv_xi2[cell_[m]];
    for (unsigned e = first_[m]; e < first_[m + 1]; ++e) d += weight_[e];
    return d;
  };
  for (size_t m = 0; m + 1 < n; m += 2) store_pair(&inv_diag_[m], 1.0 / make_pair_of(diagonal(m), diagonal(m + 1)));
  if (n % 2) inv_diag_[n - 1] = 1.0 / diagonal(n - 1);
  double rhs_dot = 0;
  for (size_t m = 0; m < n; ++m) {
    const size_t c = cell_[m];
    inv_xi2_[m] = inv_xi2[c];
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
    z_[m] = inv_diag_[m] * r_[m];
    p_[m] = z_[m];
    rz += r_[m] * z_[m];
  }
  // The vector updates two cells at a time (double_pair.hh); the sums stay in cell order.
  const size_t even = n - n % 2;
  double r_norm = std::sqrt(rr);
  auto unconverged = [&] { return r_norm > tolerance * rhs_norm && report.iterations < max_iterations; };
  while (unconverged()) {
    const double pq = apply(p_, q_);
    const double alpha = rz / pq;
    rr = 0;
    double rz_next = 0;
    for (size_t m = 0; m < even; m += 2) {
      store_pair(&x_[m], load_pair(&x_[m]) + alpha * load_pair(&p_[m]));
      const DoublePair r = load_pair(&r_[m]) - alpha * load_pair(&q_[m]);
      const DoublePair z = load_pair(&inv_diag_[m]) * r;
      store_pair(&r_[m], r);
      store_pair(&z_[m], z);
      const DoublePair rr_terms = r * r, rz_terms = r * z;
      rr += rr_terms[0];
      rr += rr_terms[1];
      rz_next += rz_terms[0];
      rz_next += rz_terms[1];
    }
    for (size_t m = even; m < n; ++m) {
      x_[m] += alpha * p_[m];
      r_[m] -= alpha * q_[m];
      rr += r_[m] * r_[m];
      z_[m] = inv_diag_[m] * r_[m];
      rz_next += r_[m] * z_[m];
    }
    r_norm = std::sqrt(rr);
    ++report.iterations;
    if (!unconverged()) break;  // the next direction would go unused
    const double beta = rz_next / rz;
    rz = rz_next;
    for (size_t m = 0; m < even; m += 2) store_pair(&p_[m], load_pair(&z_[m]) + beta * load_pair(&p_[m]));
    for (size_t m = even; m < n; ++m) p_[m] = z_[m] + beta * p_[m];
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
