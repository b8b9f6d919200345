// SphereBins: sphere centres sorted into a grid of cells (a counting sort), to
// visit every pair of spheres closer than one cell without testing all pairs.
// A small helper of the packing tools (generator, metrics); the discrete step
// has its own cell list. Box: x in [0, width], y periodic in [0, depth),
// z in [0, height]; centres outside x or z are put in the nearest edge cell, so
// no pair is missed (only more are tested).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace granflow {

class SphereBins {
 public:
  /// Cells of side >= `range` (d), the largest centre distance a caller asks
  /// about. Needs depth >= 3 range (so the periodic minimum image is unique).
  SphereBins(double width, double depth, double height, double range)
      : depth_(depth) {
    nx_ = std::max(1, static_cast<int>(std::floor(width / range)));
    ny_ = std::max(1, static_cast<int>(std::floor(depth / range)));
    nz_ = std::max(1, static_cast<int>(std::floor(height / range)));
    inv_x_ = nx_ / width, inv_y_ = ny_ / depth, inv_z_ = nz_ / height;
    start_.assign(static_cast<size_t>(nx_) * ny_ * nz_ + 1, 0);
  }

  /// Whether the y cells are enough for the periodic pair visit (>= 3).
  bool periodic_ok() const { return ny_ >= 3; }

  /// Sorts the n centres into cells; y must lie in [0, depth).
  void build(const double* x, const double* y, const double* z, size_t n) {
    cell_.resize(n);
    order_.resize(n);
    std::fill(start_.begin(), start_.end(), 0);
    for (size_t i = 0; i < n; ++i) {
      const int ix = std::clamp(static_cast<int>(x[i] * inv_x_), 0, nx_ - 1);
      const int iy = std::clamp(static_cast<int>(y[i] * inv_y_), 0, ny_ - 1);
      const int iz = std::clamp(static_cast<int>(z[i] * inv_z_), 0, nz_ - 1);
      cell_[i] = (iz * ny_ + iy) * nx_ + ix;
      ++start_[cell_[i] + 1];
    }
    for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    std::vector<std::int32_t> fill(start_.begin(), start_.end() - 1);
    for (size_t i = 0; i < n; ++i) order_[fill[cell_[i]]++] = static_cast<std::int32_t>(i);
  }

  /// Sphere indices in cell order (cells x fastest, then y, then z).
  const std::vector<std::int32_t>& order() const { return order_; }

  /// Calls f(i, j, dx, dy, dz) once for each pair in the same or adjacent cells,
  /// with (dx, dy, dz) = centre j - centre i, y by the minimum image.
  template <class F>
  void for_each_pair(const double* x, const double* y, const double* z, F&& f) const {
    const double half = depth_ / 2;
    for (int iz = 0; iz < nz_; ++iz)
      for (int iy = 0; iy < ny_; ++iy)
        for (int ix = 0; ix < nx_; ++ix) {
          const int c = (iz * ny_ + iy) * nx_ + ix;
          const int b0 = start_[c], b1 = start_[c + 1];
          if (b0 == b1) continue;
          for (int k = 0; k < 14; ++k) {
            const int jx = ix + kHalf[k][0], jy0 = iy + kHalf[k][1], jz = iz + kHalf[k][2];
            if (jx < 0 || jx >= nx_ || jz >= nz_) continue;
            const int jy = (jy0 + ny_) % ny_;
            const int d = (jz * ny_ + jy) * nx_ + jx;
            const int e0 = start_[d], e1 = start_[d + 1];
            for (int a = b0; a < b1; ++a) {
              const int i = order_[a];
              const double xi = x[i], yi = y[i], zi = z[i];
              for (int b = (k == 0 ? a + 1 : e0); b < e1; ++b) {
                const int j = order_[b];
                double dy = y[j] - yi;
                if (dy > half) dy -= depth_;
                else if (dy < -half) dy += depth_;
                f(i, j, x[j] - xi, dy, z[j] - zi);
              }
            }
          }
        }
  }

 private:
  /// The cell itself and the 13 neighbours "after" it (each adjacent pair once).
  static constexpr int kHalf[14][3] = {
      {0, 0, 0},   {1, 0, 0},   {-1, 1, 0},  {0, 1, 0},  {1, 1, 0},  {-1, -1, 1}, {0, -1, 1},
      {1, -1, 1},  {-1, 0, 1},  {0, 0, 1},   {1, 0, 1},  {-1, 1, 1}, {0, 1, 1},   {1, 1, 1}};

  double depth_;                      ///< periodic y extent, d
  int nx_, ny_, nz_;                  ///< cells along x, y, z
  double inv_x_, inv_y_, inv_z_;      ///< cells per d along x, y, z
  std::vector<std::int32_t> start_;   ///< first index in order_ of each cell; one past the end last
  std::vector<std::int32_t> cell_;    ///< cell of each sphere
  std::vector<std::int32_t> order_;   ///< sphere indices sorted by cell
};

}  // namespace granflow
