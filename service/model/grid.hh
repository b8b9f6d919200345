// Grid: geometry of the staggered continuum grid (Wilkins layout).
//
// Cells (i, j, k), i < nx, j < ny, k < nz, centred at
//   x = (i + 1/2) h, y = (j + 1/2) hy, z = (k + 1/2) h,
// hold the stress, phi and the level set. Nodes (cell corners) (i, j, k),
// i <= nx, j < ny (periodic in y: node ny is node 0), k <= nz, at
//   x = i h, y = j hy, z = k h,
// hold the velocity. Origin at (0, 0, 0): x from wall to wall, z up from the base.
// Arrays are flat with x fastest, then y, then z (the session file's order).
#pragma once

#include <cstddef>

namespace granflow {

struct Grid {
  int nx = 0, ny = 0, nz = 0;  ///< cells in x, y, z
  double h = 0;                ///< spacing in x and z, d
  double hy = 0;               ///< spacing in y, d (depth / ny)

  /// Grid for a container width x depth x height and requested spacing h;
  /// nx = round(width / h) so the walls lie on nodes (h is adjusted to width / nx),
  /// nz = ceil(height / h), ny = y_layers (depth / ny apart).
  static Grid for_container(double width, double depth, double height, double h, int y_layers);

  size_t cells() const { return size_t(nx) * ny * nz; }
  size_t nodes() const { return size_t(nx + 1) * ny * (nz + 1); }
  double cell_volume() const { return h * hy * h; }

  size_t cell(int i, int j, int k) const { return (size_t(k) * ny + j) * nx + i; }
  size_t node(int i, int j, int k) const { return (size_t(k) * ny + wrap_y(j)) * (nx + 1) + i; }
  /// (i, j, k) of cell index c, the inverse of cell(); one division on a plane grid (ny = 1).
  void cell_ijk(size_t c, int& i, int& j, int& k) const {
    const size_t row = c / size_t(nx);  // k ny + j
    i = int(c - row * size_t(nx));
    if (ny == 1) {
      j = 0;
      k = int(row);
      return;
    }
    j = int(row % size_t(ny));
    k = int(row / size_t(ny));
  }
  /// j folded into 0..ny-1 (periodic y); cheap for the neighbours j in -ny..2ny-1.
  int wrap_y(int j) const {
    if (j < 0) j += ny;
    if (j >= ny) j -= ny;
    return (j >= 0 && j < ny) ? j : ((j % ny) + ny) % ny;
  }

  double cell_x(int i) const { return (i + 0.5) * h; }
  double cell_y(int j) const { return (j + 0.5) * hy; }
  double cell_z(int k) const { return (k + 0.5) * h; }
  double node_x(int i) const { return i * h; }
  double node_z(int k) const { return k * h; }
  double width() const { return nx * h; }
  double height() const { return nz * h; }
};

}  // namespace granflow
