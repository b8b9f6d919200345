#include "model/discrete/deposition.hh"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "model/verify.hh"

namespace granflow {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Cloud-in-cell weights onto cell centres along one clamped axis of n cells
/// of spacing h: the two cells i0, i1 and the weight w1 of i1 (w0 = 1 - w1).
/// A centre outside 0..n-1 is folded onto the end cell (its weight kept).
struct AxisWeights {
  int i0, i1;
  double w1;
};

inline AxisWeights clamped_cic(double x, double inv_h, int n) {
  const double u = x * inv_h - 0.5;  // position in cell-centre units
  const double fl = std::floor(u);
  int i0 = int(fl);
  double w1 = u - fl;
  if (i0 < 0) return {0, 0, 0.0};               // below the first centre: all weight on cell 0
  if (i0 >= n - 1) return {n - 1, n - 1, 0.0};  // above the last centre: all on cell n - 1
  return {i0, i0 + 1, w1};
}

/// The same along the periodic axis: indices wrap.
inline AxisWeights periodic_cic(double y, double inv_h, int n) {
  const double u = y * inv_h - 0.5;
  const double fl = std::floor(u);
  const double w1 = u - fl;
  int i0 = int(fl) % n;
  if (i0 < 0) i0 += n;
  int i1 = i0 + 1 == n ? 0 : i0 + 1;
  return {i0, i1, w1};
}

/// Linear interpolation weights between nodes 0..n along a clamped axis:
/// node i0, i0 + 1 and the weight of i0 + 1, clamped to the end nodes outside.
inline AxisWeights clamped_nodes(double x, double inv_h, int n_cells) {
  const double u = std::clamp(x * inv_h, 0.0, double(n_cells));
  int i0 = std::min(int(u), n_cells - 1);
  return {i0, i0 + 1, u - i0};
}

}  // namespace

void deposit_volume_fraction(const Grid& grid, const Particles& p, std::vector<double>& phi, WorkerPool* pool) {
  VERIFY(grid.cells() > 0, "deposition needs a grid");
  phi.assign(grid.cells(), 0.0);
  const double inv_h = 1 / grid.h, inv_hy = 1 / grid.hy;
  const double inv_cell = 1 / grid.cell_volume();
  // Deposits particle n's weights on the cell rows k_lo <= k < k_hi (banded =
  // false: on all rows, no checks). Taking the particles in index order, each
  // cell sums its contributions in the same order however the rows are split.
  const auto deposit_particle = [&]<bool banded>(size_t n, int k_lo, int k_hi) {
    const AxisWeights az = clamped_cic(p.z[n], inv_h, grid.nz);
    const double d = p.diameter[n];
    const double v = kPi * d * d * d / 6.0 * inv_cell;  // V_p / V_cell
    const AxisWeights ax = clamped_cic(p.x[n], inv_h, grid.nx);
    const AxisWeights ay = periodic_cic(p.y[n], inv_hy, grid.ny);
    const double wx[2] = {1 - ax.w1, ax.w1}, wy[2] = {1 - ay.w1, ay.w1}, wz[2] = {1 - az.w1, az.w1};
    const int ix[2] = {ax.i0, ax.i1}, iy[2] = {ay.i0, ay.i1}, iz[2] = {az.i0, az.i1};
    for (int c = 0; c < 2; ++c) {
      if (banded && (iz[c] < k_lo || iz[c] >= k_hi)) continue;
      for (int b = 0; b < 2; ++b) {
        const double wzy = v * wz[c] * wy[b];
        double* row = &phi[grid.cell(0, iy[b], iz[c])];
        row[ix[0]] += wzy * wx[0];
        row[ix[1]] += wzy * wx[1];
      }
    }
  };
  const size_t n_particles = p.size();
  const int parts = pool ? pool->threads() : 1;
  if (parts == 1) {
    for (size_t n = 0; n < n_particles; ++n) deposit_particle.template operator()<false>(n, 0, grid.nz);
    return;
  }
  // One band of rows per thread, holding about equal numbers of particles; a
  // particle reaches the rows lowest[n] and lowest[n] + 1.
  std::vector<int> lowest(n_particles);
  std::vector<size_t> per_row(size_t(grid.nz), 0);
  for (size_t n = 0; n < n_particles; ++n) {
    lowest[n] = clamped_cic(p.z[n], inv_h, grid.nz).i0;
    ++per_row[size_t(lowest[n])];
  }
  std::vector<int> band_start(size_t(parts) + 1, grid.nz);
  band_start[0] = 0;
  size_t seen = 0;
  int band = 1;
  for (int k = 0; k < grid.nz && band < parts; ++k) {
    seen += per_row[size_t(k)];
    while (band < parts && seen * size_t(parts) >= size_t(band) * n_particles) band_start[size_t(band++)] = k + 1;
  }
  // Each band visits its own particles only, picked in index order by a
  // branch-free compaction (the particles are not stored by height).
  VERIFY(n_particles < std::numeric_limits<std::uint32_t>::max(), "too many particles for 32-bit indices");
  std::vector<std::vector<std::uint32_t>> visits(static_cast<size_t>(parts));
  pool->for_blocks(size_t(parts), [&](size_t t) {
    const int k_lo = band_start[t], k_hi = band_start[t + 1];
    if (k_lo >= k_hi) return;
    std::vector<std::uint32_t>& mine = visits[t];
    mine.resize(n_particles);
    // lowest in [k_lo - 1, k_hi - 1], as one unsigned comparison.
    const unsigned span = unsigned(k_hi - k_lo + 1);
    size_t count = 0;
    for (size_t n = 0; n < n_particles; ++n) {
      mine[count] = std::uint32_t(n);
      count += unsigned(lowest[n] - (k_lo - 1)) < span;
    }
    for (size_t q = 0; q < count; ++q) deposit_particle.template operator()<true>(mine[q], k_lo, k_hi);
  });
}

void interpolate_nodes(const Grid& grid, const std::vector<double>& node_values, const Particles& p,
                       ParticleVectors& out, WorkerPool* pool) {
  VERIFY(node_values.size() == 3 * grid.nodes(), "node field needs 3 values per node");
  out.resize(p.size());
  const double inv_h = 1 / grid.h, inv_hy = 1 / grid.hy;
  const double* f = node_values.data();
  for_ranges(pool, p.size(), 512, [&](size_t first, size_t end) {
    for (size_t n = first; n < end; ++n) {
      const AxisWeights ax = clamped_nodes(p.x[n], inv_h, grid.nx);
      const AxisWeights az = clamped_nodes(p.z[n], inv_h, grid.nz);
      // Periodic in y: nodes j hy, node ny is node 0.
      const double v = p.y[n] * inv_hy;
      const double fl = std::floor(v);
      const double wy1 = v - fl;
      const int j0 = grid.wrap_y(int(fl)), j1 = grid.wrap_y(int(fl) + 1);
      const double wx[2] = {1 - ax.w1, ax.w1}, wy[2] = {1 - wy1, wy1}, wz[2] = {1 - az.w1, az.w1};
      const int jy[2] = {j0, j1}, kz[2] = {az.i0, az.i1};
      double sx = 0, sy = 0, sz = 0;
      for (int c = 0; c < 2; ++c)
        for (int b = 0; b < 2; ++b) {
          const double wzy = wz[c] * wy[b];
          const double* node0 = f + 3 * grid.node(ax.i0, jy[b], kz[c]);  // node (i0, j, k); i0 + 1 follows it
          const double w0 = wzy * wx[0], w1 = wzy * wx[1];
          sx += w0 * node0[0] + w1 * node0[3];
          sy += w0 * node0[1] + w1 * node0[4];
          sz += w0 * node0[2] + w1 * node0[5];
        }
      out.x[n] = sx, out.y[n] = sy, out.z[n] = sz;
    }
  });
}

double interpolate_cells(const Grid& grid, const std::vector<double>& cell_values, double x, double y, double z) {
  const AxisWeights ax = clamped_cic(x, 1 / grid.h, grid.nx), az = clamped_cic(z, 1 / grid.h, grid.nz);
  const AxisWeights ay = periodic_cic(y, 1 / grid.hy, grid.ny);
  auto row = [&](int j, int k) {
    const double* f = &cell_values[grid.cell(0, j, k)];
    return (1 - ax.w1) * f[ax.i0] + ax.w1 * f[ax.i1];
  };
  auto layer = [&](int k) { return (1 - ay.w1) * row(ay.i0, k) + ay.w1 * row(ay.i1, k); };
  return (1 - az.w1) * layer(az.i0) + az.w1 * layer(az.i1);
}

}  // namespace granflow
