#include "model/continuum/level_set.hh"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/double_pair.hh"

namespace granflow {

void fill_from_level_set(const Grid& g, const std::vector<double>& level_set,
                         const std::vector<double>& solid_fraction, std::vector<double>& fill) {
  // Two cells at a time (the division as a pair, double_pair.hh), then the last one.
  const size_t n = g.cells(), even = n - n % 2;
  for (size_t c = 0; c < even; c += 2) {
    const DoublePair material = clamp_of(0.5 - load_pair(&level_set[c]) / g.h, 0.0, 1.0);
    store_pair(&fill[c], max_of(splat<DoublePair>(0.0), material - load_pair(&solid_fraction[c])));
  }
  for (size_t c = even; c < n; ++c) {
    const double material = std::clamp(0.5 - level_set[c] / g.h, 0.0, 1.0);
    fill[c] = std::max(0.0, material - solid_fraction[c]);
  }
}

namespace {

/// Neighbours of a cell along the axes that exist (x, z always; y when ny > 1),
/// with their (i, j, k).
struct Neighbours {
  size_t index[6];
  double spacing[6];
  int i[6], j[6], k[6];
  int count = 0;
};

Neighbours neighbours(const Grid& g, int i, int j, int k) {
  Neighbours n;
  auto add = [&](int ii, int jj, int kk, double h) {
    n.i[n.count] = ii;
    n.j[n.count] = g.wrap_y(jj);
    n.k[n.count] = kk;
    n.index[n.count] = g.cell(ii, n.j[n.count], kk);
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
/// smaller known value), first order. weight[axis] = 1 / h_axis^2.
double eikonal_update(const Grid& g, const std::vector<double>& dist, const std::vector<char>& known, int i, int j,
                      int k, const double weight[3]) {
  const double inf = std::numeric_limits<double>::infinity();
  double a[3] = {inf, inf, inf};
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
  // Sort the axes by a (stably, ties in axis order), and add them while the
  // solution exceeds the next a.
  int order[3] = {0, 1, 2};
  for (int n = 1; n < 3; ++n)
    for (int m = n; m > 0 && a[order[m]] < a[order[m - 1]]; --m) std::swap(order[m], order[m - 1]);
  // The roots with the first one and the first two axes, their square roots
  // and divisions as a pair (the third axis, 3D only, after them).
  // Each solves sum_w d^2 - 2 sum_wa d + sum_wa2 - 1 = 0 for the larger root.
  double sum_w[3], sum_wa[3], disc[3];
  double w_total = 0, wa_total = 0, wa2_total = 0;
  for (int n = 0; n < 3; ++n) {
    const int ax = order[n];
    const double w = weight[ax];
    w_total += w;
    wa_total += w * a[ax];
    wa2_total += w * a[ax] * a[ax];
    sum_w[n] = w_total;
    sum_wa[n] = wa_total;
    disc[n] = wa_total * wa_total - w_total * (wa2_total - 1.0);
  }
  const DoublePair root = (make_pair_of(sum_wa[0], sum_wa[1]) + sqrt_of(make_pair_of(disc[0], disc[1]))) /
                          make_pair_of(sum_w[0], sum_w[1]);
  double result = inf;
  for (int n = 0; n < 3; ++n) {
    if (!std::isfinite(a[order[n]])) break;
    if (disc[n] < 0) break;
    const double d = n < 2 ? root[n] : (sum_wa[2] + std::sqrt(disc[2])) / sum_w[2];
    result = d;
    if (n + 1 < 3 && std::isfinite(a[order[n + 1]]) && d <= a[order[n + 1]]) break;
  }
  return result;
}

/// The unknown cells of the marching front with a finite distance, taken
/// smallest (distance, cell) first: a binary heap of cells, each in it once,
/// knowing its place so a decreased distance moves it up. It pops the cells in
/// the order a heap of (distance, cell) pairs pushed at every decrease does
/// (that one skips the stale pairs), without the stale pairs.
class FrontHeap {
 public:
  FrontHeap(const std::vector<double>& dist, size_t cells) : dist_(dist), place_(cells, kAbsent) {}
  bool empty() const { return heap_.empty(); }
  /// Cell c, whose distance just decreased: added, or moved up.
  void decreased(size_t c) {
    if (place_[c] == kAbsent) {
      place_[c] = heap_.size();
      heap_.push_back(c);
    }
    sift_up(place_[c]);
  }
  /// Removes and returns the first cell.
  size_t pop() {
    const size_t first = heap_.front();
    place_[first] = kAbsent;
    const size_t last = heap_.back();
    heap_.pop_back();
    if (!heap_.empty()) {
      heap_[0] = last;
      place_[last] = 0;
      sift_down(0);
    }
    return first;
  }

 private:
  static constexpr size_t kAbsent = ~size_t(0);
  bool before(size_t a, size_t b) const { return dist_[a] < dist_[b] || (!(dist_[b] < dist_[a]) && a < b); }
  void put(size_t at, size_t c) {
    heap_[at] = c;
    place_[c] = at;
  }
  void sift_up(size_t at) {
    const size_t c = heap_[at];
    while (at > 0 && before(c, heap_[(at - 1) / 2])) {
      put(at, heap_[(at - 1) / 2]);
      at = (at - 1) / 2;
    }
    put(at, c);
  }
  void sift_down(size_t at) {
    const size_t c = heap_[at], size = heap_.size();
    for (;;) {
      size_t child = 2 * at + 1;
      if (child >= size) break;
      if (child + 1 < size && before(heap_[child + 1], heap_[child])) ++child;
      if (!before(heap_[child], c)) break;
      put(at, heap_[child]);
      at = child;
    }
    put(at, c);
  }

  const std::vector<double>& dist_;
  std::vector<size_t> heap_;   ///< cells, heap-ordered by before()
  std::vector<size_t> place_;  ///< per cell: its index in heap_, or kAbsent
};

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
  const double weight[3] = {1.0 / (g.h * g.h), 1.0 / (g.hy * g.hy), 1.0 / (g.h * g.h)};
  FrontHeap heap(dist, n);
  auto push_neighbours = [&](size_t c) {
    int i, j, k;
    g.cell_ijk(c, i, j, k);
    const Neighbours nb = neighbours(g, i, j, k);
    for (int q = 0; q < nb.count; ++q) {
      const size_t m = nb.index[q];
      if (known[m]) continue;
      const double d = eikonal_update(g, dist, known, nb.i[q], nb.j[q], nb.k[q], weight);
      if (d < dist[m]) {
        dist[m] = d;
        heap.decreased(m);
      }
    }
  };
  for (size_t c = 0; c < n; ++c)
    if (known[c]) push_neighbours(c);
  while (!heap.empty()) {
    const size_t c = heap.pop();
    known[c] = 1;
    push_neighbours(c);
  }
  for (size_t c = 0; c < n; ++c)
    if (std::isfinite(dist[c])) psi[c] = psi[c] < 0 ? -dist[c] : dist[c];
}

}  // namespace granflow
