#include "model/discrete/cell_strain.hh"

#include <algorithm>
#include <cmath>

#include "model/verify.hh"

namespace granflow {

namespace {

/// |sym(grad D)| at the centre of cell (i, j, k).
inline double strain_at(const Grid& g, const double* d, int i, int j, int k, double inv_4h, double inv_4hy) {
  // Corner c = (a, b, e) in {0,1}^3 at node (i + a, j + b, k + e).
  const double* n[2][2][2];
  for (int e = 0; e < 2; ++e)
    for (int b = 0; b < 2; ++b) {
      const double* row = d + 3 * g.node(i, j + b, k + e);  // node i; i + 1 follows it
      n[0][b][e] = row;
      n[1][b][e] = row + 3;
    }
  double grad[3][3];  // grad[q][axis] = dD_q / dx_axis
  for (int q = 0; q < 3; ++q) {
    double gx = 0, gy = 0, gz = 0;
    for (int u = 0; u < 2; ++u)
      for (int v = 0; v < 2; ++v) {
        gx += n[1][u][v][q] - n[0][u][v][q];
        gy += n[u][1][v][q] - n[u][0][v][q];
        gz += n[u][v][1][q] - n[u][v][0][q];
      }
    grad[q][0] = gx * inv_4h, grad[q][1] = g.ny > 1 ? gy * inv_4hy : 0.0, grad[q][2] = gz * inv_4h;
  }
  const double exy = 0.5 * (grad[0][1] + grad[1][0]), exz = 0.5 * (grad[0][2] + grad[2][0]);
  const double eyz = 0.5 * (grad[1][2] + grad[2][1]);
  return std::sqrt(grad[0][0] * grad[0][0] + grad[1][1] * grad[1][1] + grad[2][2] * grad[2][2] +
                   2 * (exy * exy + exz * exz + eyz * eyz));
}

}  // namespace

void cell_strain(const Grid& g, const std::vector<double>& displacement, std::vector<double>& strain) {
  VERIFY(displacement.size() == 3 * g.nodes(), "displacement needs 3 values per node");
  strain.resize(g.cells());
  const double inv_4h = 0.25 / g.h, inv_4hy = 0.25 / g.hy;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) strain[g.cell(i, j, k)] = strain_at(g, displacement.data(), i, j, k, inv_4h, inv_4hy);
}

double max_cell_strain(const Grid& g, const std::vector<double>& displacement, const std::vector<double>& fill) {
  VERIFY(displacement.size() == 3 * g.nodes() && fill.size() == g.cells(), "strain needs node and cell fields");
  const double inv_4h = 0.25 / g.h, inv_4hy = 0.25 / g.hy;
  double largest = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        if (fill[g.cell(i, j, k)] > 0)
          largest = std::max(largest, strain_at(g, displacement.data(), i, j, k, inv_4h, inv_4hy));
  return largest;
}

void relaxed_cells(const Grid& g, const std::vector<double>& strain, double tolerance, std::vector<std::uint8_t>& relax) {
  VERIFY(strain.size() == g.cells(), "strain needs one value per cell");
  relax.assign(g.cells(), 0);
  const int dy = g.ny > 1 ? 1 : 0;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        if (!(strain[g.cell(i, j, k)] > tolerance)) continue;
        for (int b = std::max(0, k - 1); b <= std::min(g.nz - 1, k + 1); ++b)
          for (int a = -dy; a <= dy; ++a)
            for (int e = std::max(0, i - 1); e <= std::min(g.nx - 1, i + 1); ++e) relax[g.cell(e, g.wrap_y(j + a), b)] = 1;
      }
}

size_t particles_in_cells(const Grid& g, const Particles& p, const std::vector<std::uint8_t>& cell_flag,
                          std::vector<std::uint8_t>& flag, WorkerPool* pool) {
  VERIFY(cell_flag.size() == g.cells(), "cell flags need one value per cell");
  flag.resize(p.size());
  constexpr size_t kBlock = 4096;
  std::vector<size_t> block_count((p.size() + kBlock - 1) / kBlock, 0);
  for_ranges(pool, p.size(), kBlock, [&](size_t first, size_t end) {
    size_t count = 0;
    for (size_t n = first; n < end; ++n) {
      const int i = std::clamp(int(std::floor(p.x[n] / g.h)), 0, g.nx - 1);
      const int j = std::clamp(int(std::floor(p.y[n] / g.hy)), 0, g.ny - 1);
      const int k = std::clamp(int(std::floor(p.z[n] / g.h)), 0, g.nz - 1);
      flag[n] = cell_flag[g.cell(i, j, k)];
      count += flag[n];
    }
    block_count[first / kBlock] = count;
  });
  size_t count = 0;
  for (size_t c : block_count) count += c;
  return count;
}

}  // namespace granflow
