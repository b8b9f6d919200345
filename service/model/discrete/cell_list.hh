// CellList: neighbour search for the discrete step (DESIGN.md §3 "Discrete").
//
// The container (x across 0..width between walls, y periodic in 0..depth,
// z up from the base, unbounded) is cut into bins of edge >= the largest
// diameter plus a skin (0 by default), so two spheres closer than contact +
// skin are always in neighbouring bins. build() sorts particle indices by bin
// with a counting sort (O(N), no per-particle allocation after the first
// build) and copies positions and radii into bin order, so the pair loops
// read memory contiguously. near_slots() gives the partners of one particle
// within r_i + r_j + margin (margin <= the skin), a row of the pair list
// (pair_list.hh); for_each_overlap() visits every unordered pair with
//   |x_j - x_i| < r_i + r_j
// exactly once, with the y separation taken as the minimum image. (Bins half
// as wide, a 5 x 5 x 5 stencil, halve the candidates but measured slower:
// 25 short ranges instead of 9, and 8 times the bins to sort into.)
//
// Bins in x and z are clamped at the ends (a particle slightly outside a wall
// or far above the pile lands in the end bin), which keeps neighbours in
// neighbouring bins. In y the bins wrap; with fewer than three bins across the
// depth a single y bin is used so a neighbour bin is never visited twice.
// The minimum image is unique only when depth >= 2 * (largest diameter);
// build() checks it.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "model/discrete/particles.hh"
#include "model/worker_pool.hh"

namespace granflow {

class CellList {
 public:
  /// Container cross-section: width (x, between walls) and periodic depth (y), d.
  /// skin: the bin edge is at least the largest diameter of each build plus this, d.
  CellList(double width, double depth, double skin = 0.0);

  /// Bins `p` (positions and diameters are copied; `p` may change afterwards).
  /// O(N). The z range is taken from the particles.
  /// The copies into bin order run on `pool` (null: the calling thread).
  void build(const Particles& p, WorkerPool* pool = nullptr);

  /// Appends to `out` every slot b != a closer to slot a than contact + margin
  /// (|x_b - x_a| < r_a + r_b + margin, y minimum image), in slot order of the
  /// 3 x 3 x 3 bins around a's. Reads only: threads may call it for different
  /// slots at once.
  void near_slots(uint32_t a, double margin, std::vector<uint32_t>& out) const;

  /// Calls f(i, j, dx, dy, dz, distance, overlap > 0) for every pair of touching
  /// spheres, once per pair, with particle indices (into the Particles given to
  /// build()); (dx, dy, dz) = x_j - x_i with dy the minimum image, d.
  template <class F>
  void for_each_overlap(F&& f) const {
    std::vector<uint32_t> near;
    const double depth = depth_, half_depth = 0.5 * depth_;
    for (uint32_t a = 0; a < uint32_t(size()); ++a) {
      near.clear();
      near_slots(a, 0.0, near);
      for (uint32_t b : near) {
        if (b < a) continue;  // the pair once, from its lower slot
        const double dx = sx_[b] - sx_[a], dz = sz_[b] - sz_[a];
        double dy = sy_[b] - sy_[a];
        dy += (dy < -half_depth ? depth : 0.0) - (dy > half_depth ? depth : 0.0);  // minimum image
        const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
        f(size_t(order_[a]), size_t(order_[b]), dx, dy, dz, dist, sr_[a] + sr_[b] - dist);
      }
    }
  }

  size_t size() const { return order_.size(); }
  /// Particle index (into the built Particles) of bin-order slot s.
  size_t index(size_t slot) const { return order_[slot]; }
  /// Bin-order slot of particle i (the inverse of index()).
  size_t slot(size_t i) const { return slot_of_[i]; }
  /// Bin-ordered copies of the built positions (y wrapped into [0, depth)) and radii, d.
  const std::vector<double>& sorted_x() const { return sx_; }
  const std::vector<double>& sorted_y() const { return sy_; }
  const std::vector<double>& sorted_z() const { return sz_; }
  const std::vector<double>& sorted_radius() const { return sr_; }

  /// Bins along x, y, z of the last build, and their edges, d.
  std::array<int, 3> bins() const { return {nbx_, nby_, nbz_}; }
  std::array<double, 3> bin_edges() const { return {bx_, by_, bz_}; }
  double width() const { return width_; }
  double depth() const { return depth_; }

 private:
  size_t bin_of(int ix, int iy, int iz) const { return (size_t(iz) * nby_ + iy) * nbx_ + ix; }
  /// Neighbours are up to this many bins away per axis.
  static constexpr int kReach = 1;

  double width_, depth_, skin_;
  int nbx_ = 0, nby_ = 0, nbz_ = 0;    ///< bins in x, y, z
  double bx_ = 0, by_ = 0, bz_ = 0;    ///< bin edges, d
  double z0_ = 0;                      ///< z of the lowest bin's bottom, d
  std::vector<uint32_t> bin_start_;    ///< slots of bin b: bin_start_[b] .. bin_start_[b + 1]
  std::vector<uint32_t> order_;        ///< particle index of each slot
  std::vector<uint32_t> slot_of_;      ///< slot of each particle (its bin during build())
  std::vector<uint32_t> slot_bin_;     ///< bin of each slot
  std::vector<double> sx_, sy_, sz_, sr_;  ///< bin-ordered x, y (wrapped), z, radius, d
};

}  // namespace granflow
