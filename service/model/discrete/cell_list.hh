// CellList: neighbour search for the discrete step (DESIGN.md §3 "Discrete").
//
// The container (x across 0..width between walls, y periodic in 0..depth,
// z up from the base, unbounded) is cut into bins of edge >= the largest
// diameter plus a skin (0 by default), so two spheres closer than contact +
// skin are always in neighbouring bins. build() sorts particle indices by bin with a
// counting sort (O(N), no per-particle allocation after the first build) and
// copies positions and radii into bin order, so the pair loop reads memory
// contiguously. for_each_overlap() visits every unordered pair with
//   |x_j - x_i| < r_i + r_j
// exactly once, with the y separation taken as the minimum image;
// for_each_near_sorted() every pair closer than r_i + r_j + margin (margin <=
// the skin), for the pair list (pair_list.hh); near_rows() the same pairs as
// rows (each slot's partners, from its side), for a list built on threads.
//
// Bins in x and z are clamped at the ends (a particle slightly outside a wall
// or far above the pile lands in the end bin), which keeps neighbours in
// neighbouring bins. In y the bins wrap; with fewer than three bins across the
// depth a single y bin is used so a neighbour bin is never visited twice.
// The minimum image is unique only when depth >= 2 * (bin edge); build()
// checks it.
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

  /// Calls f(slot_i, slot_j, dx, dy, dz, distance, overlap) for every pair of
  /// spheres closer than contact + margin (0 <= margin <= skin), once per pair:
  /// overlap = r_i + r_j - distance > -margin, d. slot_* are positions in bin
  /// order (use index(slot) for the particle index); (dx, dy, dz) = x_j - x_i
  /// with dy the minimum image, d; distance = |(dx, dy, dz)|, d.
  /// With bin_flag (one per bin, flag_bins()), pairs of two unflagged bins are skipped.
  template <class F>
  void for_each_near_sorted(double margin, F&& f, const std::uint8_t* bin_flag = nullptr) const;

  /// The rows of slots first .. end - 1 (any range): for each slot a, every
  /// slot b != a closer than contact + margin (the pairs for_each_near_sorted()
  /// finds, with the same bits), sorted by particle index, appended to `rows`
  /// (used as a buffer: grown, never shrunk; returns the entries written) and
  /// its length written to lengths[a - first]. With slot_flag (one per slot)
  /// and its bin_flag (flag_bins()), an unflagged slot's row holds only flagged
  /// slots. `keys` is scratch. Reads only: threads may search different ranges at once.
  size_t near_rows(size_t first, size_t end, double margin, const std::uint8_t* slot_flag,
                   const std::uint8_t* bin_flag, std::uint32_t* lengths, std::vector<std::uint32_t>& rows,
                   std::vector<std::uint64_t>& keys) const;

  /// Calls f(slot) for every slot of the 3 x 3 x 3 bins around the bin that
  /// holds the point (x, y, z), d (found as build() bins a particle: clamped
  /// in x and z, y wrapped), each bin once: every particle whose built
  /// position is within one bin edge of the point.
  template <class F>
  void for_each_slot_around(double x, double y, double z, F&& f) const;

  /// Flags the bins holding at least one slot with slot_flag set (one per slot).
  void flag_bins(const std::vector<std::uint8_t>& slot_flag, std::vector<std::uint8_t>& bin_flag) const;

  /// Calls f(i, j, dx, dy, dz, distance, overlap > 0) for every pair of touching
  /// spheres, once per pair, with particle indices (into the Particles given to build()).
  template <class F>
  void for_each_overlap(F&& f) const {
    for_each_near_sorted(0.0, [&](uint32_t a, uint32_t b, double dx, double dy, double dz, double dist, double ov) {
      f(size_t(order_[a]), size_t(order_[b]), dx, dy, dz, dist, ov);
    });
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

  double width_, depth_, skin_;
  int nbx_ = 0, nby_ = 0, nbz_ = 0;    ///< bins in x, y, z
  double bx_ = 0, by_ = 0, bz_ = 0;    ///< bin edges, d
  double z0_ = 0;                      ///< z of the lowest bin's bottom, d
  std::vector<uint32_t> bin_start_;    ///< slots of bin b: bin_start_[b] .. bin_start_[b + 1]
  std::vector<uint32_t> order_;        ///< particle index of each slot
  std::vector<uint32_t> slot_of_;      ///< slot of each particle (its bin during build())
  std::vector<double> sx_, sy_, sz_, sr_;  ///< bin-ordered x, y (wrapped), z, radius, d
};

template <class F>
void CellList::for_each_slot_around(double x, double y, double z, F&& f) const {
  if (bin_start_.size() < 2) return;
  const int ix = std::clamp(int(std::floor(x / bx_)), 0, nbx_ - 1);
  const int iy = std::clamp(int((y - depth_ * std::floor(y / depth_)) / by_), 0, nby_ - 1);
  const int iz = std::clamp(int(std::floor((z - z0_) / bz_)), 0, nbz_ - 1);
  const int dy_max = nby_ >= 3 ? 1 : 0;
  for (int jz = std::max(iz - 1, 0); jz <= std::min(iz + 1, nbz_ - 1); ++jz)
    for (int dy = -dy_max; dy <= dy_max; ++dy) {
      const int jy = iy + dy < 0 ? iy + dy + nby_ : (iy + dy >= nby_ ? iy + dy - nby_ : iy + dy);
      // Bins jx = ix - 1 .. ix + 1 of a row are consecutive slots.
      const uint32_t s0 = bin_start_[bin_of(std::max(ix - 1, 0), jy, jz)];
      const uint32_t s1 = bin_start_[bin_of(std::min(ix + 1, nbx_ - 1), jy, jz) + 1];
      for (uint32_t s = s0; s < s1; ++s) f(s);
    }
}

template <class F>
void CellList::for_each_near_sorted(double margin, F&& f, const std::uint8_t* bin_flag) const {
  const double half_depth = 0.5 * depth_;
  // Half stencil: the bin itself (pairs a < b) and the 13 neighbours that come
  // after it in (z, y, x) order, so each pair of bins is visited once. With a
  // single y bin the y offsets collapse to 0 (4 forward neighbours).
  struct Offset { int dx, dy, dz; };
  Offset stencil[13];
  int n_stencil = 0;
  const int dy_max = nby_ >= 3 ? 1 : 0;
  for (int dz = 0; dz <= 1; ++dz)
    for (int dy = -dy_max; dy <= dy_max; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dz > 0 || dy > 0 || (dy == 0 && dx > 0)) stencil[n_stencil++] = {dx, dy, dz};

  const double* __restrict x = sx_.data();
  const double* __restrict y = sy_.data();
  const double* __restrict z = sz_.data();
  const double* __restrict r = sr_.data();
  const double depth = depth_;
  // Tests particle a (its values held in registers) against slots b0..b1.
  auto test_range = [&f, x, y, z, r, depth, half_depth, margin](uint32_t a, uint32_t b0, uint32_t b1) {
    const double xa = x[a], ya = y[a], za = z[a], ra = r[a];
    for (uint32_t b = b0; b < b1; ++b) {
      const double dx = x[b] - xa, dz = z[b] - za;
      double dy = y[b] - ya;
      dy += (dy < -half_depth ? depth : 0.0) - (dy > half_depth ? depth : 0.0);  // minimum image
      const double reach = ra + r[b], cutoff = reach + margin;
      const double d2 = dx * dx + dy * dy + dz * dz;
      if (d2 < cutoff * cutoff) {
        const double dist = std::sqrt(d2);
        f(a, b, dx, dy, dz, dist, reach - dist);
      }
    }
  };

  for (int iz = 0; iz < nbz_; ++iz)
    for (int iy = 0; iy < nby_; ++iy)
      for (int ix = 0; ix < nbx_; ++ix) {
        const size_t home = bin_of(ix, iy, iz);
        const uint32_t a0 = bin_start_[home], a1 = bin_start_[home + 1];
        if (a0 == a1) continue;
        const bool home_flagged = !bin_flag || bin_flag[home];
        if (home_flagged)
          for (uint32_t a = a0; a < a1; ++a) test_range(a, a + 1, a1);
        for (int s = 0; s < n_stencil; ++s) {
          const int jx = ix + stencil[s].dx, jz = iz + stencil[s].dz;
          if (jx < 0 || jx >= nbx_ || jz >= nbz_) continue;
          int jy = iy + stencil[s].dy;
          jy = jy < 0 ? jy + nby_ : (jy >= nby_ ? jy - nby_ : jy);
          const size_t other = bin_of(jx, jy, jz);
          const uint32_t b0 = bin_start_[other], b1 = bin_start_[other + 1];
          if (b0 == b1 || (!home_flagged && !bin_flag[other])) continue;
          for (uint32_t a = a0; a < a1; ++a) test_range(a, b0, b1);
        }
      }
}

}  // namespace granflow
