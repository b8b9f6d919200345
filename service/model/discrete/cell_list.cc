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

size_t CellList::near_rows(size_t first, size_t end, double margin, const std::uint8_t* slot_flag,
                           const std::uint8_t* bin_flag, std::uint32_t* lengths, std::vector<std::uint32_t>& rows,
                           std::vector<std::uint64_t>& keys) const {
  size_t used = 0;
  if (first >= end) return used;
  const double* __restrict x = sx_.data();
  const double* __restrict y = sy_.data();
  const double* __restrict z = sz_.data();
  const double* __restrict r = sr_.data();
  const double depth = depth_, half_depth = 0.5 * depth_;
  const int dy_max = nby_ >= 3 ? 1 : 0;
  // A range of slots to test, and whether its y separations can need the
  // minimum image: across the seam, or with fewer than 5 bins across the depth.
  // Elsewhere |dy| < 2 bin edges <= 0.4 depth, where for_each_near_sorted()'s
  // image adds 0.0 (the same bits without it).
  struct Range {
    std::uint32_t b0, b1;
    bool image;
    std::uint32_t first_bin = 0;  ///< of a run: its first bin
  };
  // Appends to out the slots of q closer to a than contact + margin (with
  // kFlaggedOnly: flagged ones only); for_each_near_sorted()'s arithmetic from
  // the other side, the same bits (x_a - x_b = -(x_b - x_a) exactly), so the
  // same pairs pass. Branch-free.
  const auto append = [&]<bool kImage, bool kFlaggedOnly>(std::uint32_t a, const Range& q, std::uint32_t* __restrict out,
                                                          size_t count) {
    const double xa = x[a], ya = y[a], za = z[a], ra = r[a];
    for (std::uint32_t b = q.b0; b < q.b1; ++b) {
      const double dx = x[b] - xa, dz = z[b] - za;
      double dy = y[b] - ya;
      if constexpr (kImage) dy += (dy < -half_depth ? depth : 0.0) - (dy > half_depth ? depth : 0.0);
      const double cutoff = (ra + r[b]) + margin;
      const double d2 = dx * dx + dy * dy + dz * dz;
      bool keep = (d2 < cutoff * cutoff) & (b != a);
      if constexpr (kFlaggedOnly) keep &= slot_flag[b] != 0;
      out[count] = b;
      count += keep;
    }
    return count;
  };
  // The 3 x 3 x 3 bins around a bin: (up to) 9 runs of 3 bins along x
  // (consecutive slots), and, for an unflagged slot, the flagged bins one by one.
  Range runs[9], flagged[27];
  const size_t n_bins = bin_start_.size() - 1;
  // The bin holding slot `first`: the last one starting at or before it.
  size_t home = size_t(std::upper_bound(bin_start_.begin(), bin_start_.end(), std::uint32_t(first)) - bin_start_.begin()) - 1;
  for (; home < n_bins && bin_start_[home] < end; ++home) {
    const std::uint32_t a0 = std::max(bin_start_[home], std::uint32_t(first));
    const std::uint32_t a1 = std::min(bin_start_[home + 1], std::uint32_t(end));
    if (a0 >= a1) continue;
    const int ix = int(home % size_t(nbx_)), iy = int(home / size_t(nbx_) % size_t(nby_));
    const int iz = int(home / (size_t(nbx_) * size_t(nby_)));
    const int jx0 = std::max(ix - 1, 0), jx1 = std::min(ix + 1, nbx_ - 1);
    int n_runs = 0, n_flagged = -1;  // -1: the flagged bins not collected yet
    size_t candidates = 0, flagged_candidates = 0;
    for (int jz = std::max(iz - 1, 0); jz <= std::min(iz + 1, nbz_ - 1); ++jz)
      for (int dy = -dy_max; dy <= dy_max; ++dy) {
        const bool seam = iy + dy < 0 || iy + dy >= nby_;
        const int jy = iy + dy < 0 ? iy + dy + nby_ : (iy + dy >= nby_ ? iy + dy - nby_ : iy + dy);
        const std::uint32_t first_bin = std::uint32_t(bin_of(jx0, jy, jz));
        const Range run{bin_start_[first_bin], bin_start_[bin_of(jx1, jy, jz) + 1], seam || nby_ < 5, first_bin};
        if (run.b0 == run.b1) continue;
        runs[n_runs++] = run;
        candidates += run.b1 - run.b0;
      }
    for (std::uint32_t a = a0; a < a1; ++a) {
      const bool all = !slot_flag || slot_flag[a];
      if (!all && n_flagged < 0) {
        n_flagged = 0;
        for (int q = 0; q < n_runs; ++q)
          for (size_t bin = runs[q].first_bin; bin <= runs[q].first_bin + size_t(jx1 - jx0); ++bin) {
            if (!bin_flag[bin] || bin_start_[bin] == bin_start_[bin + 1]) continue;
            flagged[n_flagged++] = {bin_start_[bin], bin_start_[bin + 1], runs[q].image};
            flagged_candidates += bin_start_[bin + 1] - bin_start_[bin];
          }
      }
      const size_t row0 = used, need = used + (all ? candidates : flagged_candidates);
      if (rows.size() < need) rows.resize(std::max(need, 2 * rows.size()));
      std::uint32_t* __restrict out = rows.data();
      if (all)
        for (int q = 0; q < n_runs; ++q)
          used = runs[q].image ? append.template operator()<true, false>(a, runs[q], out, used)
                               : append.template operator()<false, false>(a, runs[q], out, used);
      else
        for (int q = 0; q < n_flagged; ++q)
          used = flagged[q].image ? append.template operator()<true, true>(a, flagged[q], out, used)
                                  : append.template operator()<false, true>(a, flagged[q], out, used);
      // By particle index: an insertion sort of (index, slot) keys (rows are tens long).
      keys.resize(used - row0);
      for (size_t k = 0; k < keys.size(); ++k) {
        const std::uint64_t item = std::uint64_t(order_[out[row0 + k]]) << 32 | out[row0 + k];
        size_t m = k;
        for (; m > 0 && keys[m - 1] > item; --m) keys[m] = keys[m - 1];
        keys[m] = item;
      }
      for (size_t k = 0; k < keys.size(); ++k) out[row0 + k] = std::uint32_t(keys[k]);
      lengths[a - first] = std::uint32_t(used - row0);
    }
  }
  return used;
}
}  // namespace granflow
