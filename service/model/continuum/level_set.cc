#include "model/continuum/level_set.hh"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace granflow {

void fill_from_level_set(const Grid& g, const std::vector<double>& level_set,
                         const std::vector<double>& solid_fraction, std::vector<double>& fill) {
  for (size_t c = 0; c < g.cells(); ++c) {
    const double material = std::clamp(0.5 - level_set[c] / g.h, 0.0, 1.0);
    fill[c] = std::max(0.0, material - solid_fraction[c]);
  }
}

namespace {

/// Neighbours of a cell along the axes that exist (x, z always; y when ny > 1).
struct Neighbours {
  size_t index[6];
  double spacing[6];
  int count = 0;
};

Neighbours neighbours(const Grid& g, int i, int j, int k) {
  Neighbours n;
  auto add = [&](int ii, int jj, int kk, double h) {
    n.index[n.count] = g.cell(ii, g.wrap_y(jj), kk);
    n.spacing[n.count] = h;
    ++n.count;
  };
  if (i > 0) add(i - 1, j, k, g.h);
  if (i + 1 < g.nx) add(i + 1, j, k, g.h);
  if (k > 0) add(i, j, k - 1, g.h);
  if (k + 1 < g.nz) add(i, j, k + 1, g.h);
  if (g.ny > 1) {
    add(i, j - 1, k, g.hy);
    if (g.ny > 2) add(i, j + 1, k, g.hy);
  }
  return n;
}

/// |grad psi| at a cell by central differences (one-sided at the borders).
double gradient_norm(const Grid& g, const std::vector<double>& psi, int i, int j, int k) {
  auto diff = [&](int i0, int j0, int k0, int i1, int j1, int k1, double span) {
    return (psi[g.cell(i1, g.wrap_y(j1), k1)] - psi[g.cell(i0, g.wrap_y(j0), k0)]) / span;
  };
  const int il = std::max(i - 1, 0), ir = std::min(i + 1, g.nx - 1);
  const int kl = std::max(k - 1, 0), kr = std::min(k + 1, g.nz - 1);
  double gx = ir > il ? diff(il, j, k, ir, j, k, (ir - il) * g.h) : 0.0;
  double gz = kr > kl ? diff(i, j, kl, i, j, kr, (kr - kl) * g.h) : 0.0;
  double gy = g.ny > 2 ? diff(i, j - 1, k, i, j + 1, k, 2 * g.hy) : 0.0;
  return std::sqrt(gx * gx + gy * gy + gz * gz);
}

/// Upwind eikonal update |grad d| = 1 from the known neighbours (per axis the
/// smaller known value), first order.
double eikonal_update(const Grid& g, const std::vector<double>& dist, const std::vector<char>& known, int i, int j,
                      int k) {
  const double inf = std::numeric_limits<double>::infinity();
  double a[3] = {inf, inf, inf}, h[3] = {g.h, g.hy, g.h};
  auto take = [&](int axis, int ii, int jj, int kk) {
    const size_t c = g.cell(ii, g.wrap_y(jj), kk);
    if (known[c]) a[axis] = std::min(a[axis], dist[c]);
  };
  if (i > 0) take(0, i - 1, j, k);
  if (i + 1 < g.nx) take(0, i + 1, j, k);
  if (g.ny > 1) {
    take(1, i, j - 1, k);
    take(1, i, j + 1, k);
  }
  if (k > 0) take(2, i, j, k - 1);
  if (k + 1 < g.nz) take(2, i, j, k + 1);
  // Sort the axes by a and add them while the solution exceeds the next a.
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int p, int q) { return a[p] < a[q]; });
  double result = inf;
  double sum_w = 0, sum_wa = 0, sum_wa2 = 0;
  for (int n = 0; n < 3; ++n) {
    const int ax = order[n];
    if (!std::isfinite(a[ax])) break;
    const double w = 1.0 / (h[ax] * h[ax]);
    sum_w += w;
    sum_wa += w * a[ax];
    sum_wa2 += w * a[ax] * a[ax];
    // Solve sum_w d^2 - 2 sum_wa d + sum_wa2 - 1 = 0 for the larger root.
    const double disc = sum_wa * sum_wa - sum_w * (sum_wa2 - 1.0);
    if (disc < 0) break;
    const double d = (sum_wa + std::sqrt(disc)) / sum_w;
    result = d;
    if (n + 1 < 3 && std::isfinite(a[order[n + 1]]) && d <= a[order[n + 1]]) break;
  }
  return result;
}

}  // namespace

void reinitialize_level_set(const Grid& g, std::vector<double>& psi) {
  const size_t n = g.cells();
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(n, inf);  // unsigned distance
  std::vector<char> known(n, 0);
  // Cells next to a sign change: distance from the linear estimate psi / |grad psi|.
  bool any = false;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const size_t c = g.cell(i, j, k);
        const Neighbours nb = neighbours(g, i, j, k);
        bool interface = false;
        for (int q = 0; q < nb.count; ++q)
          if ((psi[c] < 0) != (psi[nb.index[q]] < 0)) interface = true;
        if (!interface) continue;
        const double grad = std::max(gradient_norm(g, psi, i, j, k), 1e-12);
        dist[c] = std::min(std::abs(psi[c]) / grad, std::min(g.h, g.hy));
        known[c] = 1;
        any = true;
      }
  if (!any) return;
  using Entry = std::pair<double, size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
  auto push_neighbours = [&](size_t c) {
    const int i = int(c % g.nx), j = int((c / g.nx) % g.ny), k = int(c / (size_t(g.nx) * g.ny));
    const Neighbours nb = neighbours(g, i, j, k);
    for (int q = 0; q < nb.count; ++q) {
      const size_t m = nb.index[q];
      if (known[m]) continue;
      const int mi = int(m % g.nx), mj = int((m / g.nx) % g.ny), mk = int(m / (size_t(g.nx) * g.ny));
      const double d = eikonal_update(g, dist, known, mi, mj, mk);
      if (d < dist[m]) {
        dist[m] = d;
        heap.push({d, m});
      }
    }
  };
  for (size_t c = 0; c < n; ++c)
    if (known[c]) push_neighbours(c);
  while (!heap.empty()) {
    const auto [d, c] = heap.top();
    heap.pop();
    if (known[c] || d > dist[c]) continue;
    known[c] = 1;
    push_neighbours(c);
  }
  for (size_t c = 0; c < n; ++c)
    if (std::isfinite(dist[c])) psi[c] = psi[c] < 0 ? -dist[c] : dist[c];
}

}  // namespace granflow
