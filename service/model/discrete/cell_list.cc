#include "model/discrete/cell_list.hh"

#include <algorithm>
#include <limits>

#include "model/verify.hh"

namespace granflow {

CellList::CellList(double width, double depth, double skin) : width_(width), depth_(depth), skin_(skin) {
  VERIFY(width > 0 && depth > 0 && skin >= 0, "cell list needs a positive container and skin");
}

void CellList::build(const Particles& p, WorkerPool* pool) {
  const size_t n = p.size();
  VERIFY(n < std::numeric_limits<uint32_t>::max(), "too many particles for 32-bit slots");

  // Bin edge >= the largest contact distance r_i + r_j <= max diameter, plus the skin.
  double d_max = 0, z_lo = 0, z_hi = 0;
  if (n > 0) z_lo = z_hi = p.z[0];
  for (size_t i = 0; i < n; ++i) {
    d_max = std::max(d_max, p.diameter[i]);
    z_lo = std::min(z_lo, p.z[i]);
    z_hi = std::max(z_hi, p.z[i]);
  }
  const double edge = std::max(d_max + skin_, 1e-12);
  VERIFY(std::isfinite(z_lo) && std::isfinite(z_hi), "particle position is not finite");

  nbx_ = std::max(1, int(width_ / edge));
  bx_ = width_ / nbx_;
  nby_ = std::max(1, int(depth_ / edge));
  if (nby_ < 3) nby_ = 1;  // two y bins would make the +1 and -1 neighbours the same bin
  by_ = depth_ / nby_;
  VERIFY(depth_ >= 2 * d_max, "periodic depth must be at least two diameters for a unique minimum image");
  bz_ = edge;
  z0_ = z_lo;
  const double z_bins = std::floor((z_hi - z_lo) / bz_) + 1;
  VERIFY(z_bins * nbx_ * nby_ < 1e8, "particles spread too far in z for a cell list");
  nbz_ = int(z_bins);

  const size_t n_bins = size_t(nbx_) * nby_ * nbz_;
  bin_start_.assign(n_bins + 1, 0);
  slot_of_.resize(n);
  sx_.resize(n), sy_.resize(n), sz_.resize(n), sr_.resize(n), order_.resize(n);

  // Counting sort by bin: count, prefix sum, scatter (stable in particle index).
  const double inv_bx = 1 / bx_, inv_by = 1 / by_, inv_bz = 1 / bz_;
  for (size_t i = 0; i < n; ++i) {
    const int ix = std::clamp(int(std::floor(p.x[i] * inv_bx)), 0, nbx_ - 1);
    double y = p.y[i] - depth_ * std::floor(p.y[i] / depth_);  // wrap into [0, depth)
    const int iy = std::clamp(int(y * inv_by), 0, nby_ - 1);
    const int iz = std::min(int((p.z[i] - z0_) * inv_bz), nbz_ - 1);
    const uint32_t b = uint32_t(bin_of(ix, iy, iz));
    slot_of_[i] = b;
    ++bin_start_[b + 1];
  }
  for (size_t b = 0; b < n_bins; ++b) bin_start_[b + 1] += bin_start_[b];
  // Scatter with a running cursor per bin: reuse bin_start_ shifted by one.
  std::vector<uint32_t>& cursor = slot_of_;  // overwritten in place below: bin -> slot
  for (size_t i = 0; i < n; ++i) {
    const uint32_t slot = bin_start_[cursor[i]]++;
    cursor[i] = slot;
  }
  // bin_start_[b] now holds the end of bin b: shift back to starts.
  for (size_t b = n_bins; b > 0; --b) bin_start_[b] = bin_start_[b - 1];
  bin_start_[0] = 0;
  // The copies into bin order: every particle to its own slot, so any blocks may run at once.
  for_ranges(pool, n, 4096, [&](size_t first, size_t end) {
    for (size_t i = first; i < end; ++i) {
      const uint32_t s = cursor[i];
      order_[s] = uint32_t(i);
      sx_[s] = p.x[i];
      sy_[s] = p.y[i] - depth_ * std::floor(p.y[i] / depth_);
      sz_[s] = p.z[i];
      sr_[s] = 0.5 * p.diameter[i];
    }
  });
}

void CellList::flag_bins(const std::vector<std::uint8_t>& slot_flag, std::vector<std::uint8_t>& bin_flag) const {
  const size_t nbins = bin_start_.size() - 1;
  bin_flag.assign(nbins, 0);
  for (size_t b = 0; b < nbins; ++b)
    for (uint32_t s = bin_start_[b]; s < bin_start_[b + 1]; ++s)
      if (slot_flag[s]) {
        bin_flag[b] = 1;
        break;
      }
}

}  // namespace granflow
