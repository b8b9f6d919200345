#include "model/discrete/pair_list.hh"

#include <algorithm>

#include "model/verify.hh"

namespace granflow {

PairList::PairList(double width, double depth, double skin) : skin_(skin), cells_(width, depth, skin) {
  VERIFY(skin >= 0, "pair list skin must not be negative");
}

void PairList::build(const Particles& p, std::span<const std::uint8_t> listed, WorkerPool* pool) {
  VERIFY(listed.empty() || listed.size() == p.size(), "listed mask needs one flag per particle");
  cells_.build(p, pool);
  const size_t n = cells_.size();
  all_listed_ = listed.empty();
  listed_.resize(n);
  for (size_t s = 0; s < n; ++s) listed_[s] = all_listed_ ? 1 : (listed[cells_.index(s)] != 0);
  if (!all_listed_) cells_.flag_bins(listed_, bin_flag_);
  if (pool && pool->threads() > 1) build_rows_on(*pool);
  else build_rows_from_half_list();
  ref_id_.resize(n);
  for (size_t s = 0; s < n; ++s) ref_id_[s] = p.id[cells_.index(s)];
  ++builds_;
}

void PairList::build_rows_from_half_list() {
  const size_t n = cells_.size();
  half_i_.clear(), half_j_.clear();
  const std::uint8_t* keep = listed_.data();
  cells_.for_each_near_sorted(
      skin_,
      [&](uint32_t a, uint32_t b, double, double, double, double, double) {
        if (keep[a] | keep[b]) half_i_.push_back(a), half_j_.push_back(b);
      },
      all_listed_ ? nullptr : bin_flag_.data());
  // Full CSR rows, each sorted by particle index without comparisons: count,
  // prefix sum, then fill by taking the particles in index order and appending
  // each to the rows of its partners (the half list gives both directions).
  start_.assign(n + 1, 0);
  for (size_t k = 0; k < half_i_.size(); ++k) ++start_[half_i_[k] + 1], ++start_[half_j_[k] + 1];
  for (size_t s = 0; s < n; ++s) start_[s + 1] += start_[s];
  // The unsorted rows first (into neighbour_), then transposed in index order.
  cursor_.assign(start_.begin(), start_.end() - 1);
  unsorted_.resize(start_[n]);
  for (size_t k = 0; k < half_i_.size(); ++k) {
    unsorted_[cursor_[half_i_[k]]++] = half_j_[k];
    unsorted_[cursor_[half_j_[k]]++] = half_i_[k];
  }
  neighbour_.resize(start_[n]);
  cursor_.assign(start_.begin(), start_.end() - 1);
  for (size_t i = 0; i < n; ++i) {
    const std::uint32_t s = std::uint32_t(cells_.slot(i));
    for (std::uint32_t k = start_[s]; k < start_[s + 1]; ++k) neighbour_[cursor_[unsorted_[k]]++] = s;
  }
}

void PairList::build_rows_on(WorkerPool& pool) {
  // Each block of slots finds its rows into its own buffer, the row lengths
  // into start_; after the prefix sum the buffers are copied in block order.
  const size_t n = cells_.size(), blocks = (n + kBlockSlots - 1) / kBlockSlots;
  block_rows_.resize(blocks), block_entries_.resize(blocks), block_keys_.resize(blocks);
  start_.resize(n + 1);
  start_[0] = 0;
  const std::uint8_t* slot_flag = all_listed_ ? nullptr : listed_.data();
  const std::uint8_t* bin_flag = all_listed_ ? nullptr : bin_flag_.data();
  for_ranges(&pool, n, kBlockSlots, [&](size_t first, size_t end) {
    const size_t b = first / kBlockSlots;
    block_entries_[b] =
        cells_.near_rows(first, end, skin_, slot_flag, bin_flag, &start_[first + 1], block_rows_[b], block_keys_[b]);
  });
  for (size_t s = 0; s < n; ++s) start_[s + 1] += start_[s];
  neighbour_.resize(start_[n]);
  for_ranges(&pool, n, kBlockSlots, [&](size_t first, size_t) {
    const size_t b = first / kBlockSlots;
    std::copy_n(block_rows_[b].begin(), block_entries_[b], neighbour_.begin() + start_[first]);
  });
}

bool PairList::matches(const Particles& p, std::span<const std::uint8_t> listed) const {
  if (p.size() != ref_id_.size() || builds_ == 0) return false;
  if (listed.empty() && !all_listed_) return false;
  for (size_t s = 0; s < ref_id_.size(); ++s) {
    const size_t i = cells_.index(s);
    if (p.id[i] != ref_id_[s]) return false;
    if (!listed.empty() && listed[i] && !listed_[s]) return false;
  }
  return true;
}

bool PairList::moved_beyond_half_skin(const double* x, const double* y, const double* z, WorkerPool* pool) const {
  const double* rx = cells_.sorted_x().data();
  const double* ry = cells_.sorted_y().data();
  const double* rz = cells_.sorted_z().data();
  const double depth = cells_.depth(), half_depth = 0.5 * depth, limit = 0.25 * skin_ * skin_;
  const size_t n = size();
  // Largest squared displacement per block (a max: exact in any order),
  // branch-free so the loop vectorises.
  block_worst_.assign((n + kBlockSlots - 1) / kBlockSlots, 0.0);
  for_ranges(pool, n, kBlockSlots, [&](size_t first, size_t end) {
    double worst = 0;
    for (size_t s = first; s < end; ++s) {
      const double dx = x[s] - rx[s], dz = z[s] - rz[s];
      double dy = y[s] - ry[s];
      dy += (dy < -half_depth ? depth : 0.0) - (dy > half_depth ? depth : 0.0);  // minimum image
      const double d2 = dx * dx + dy * dy + dz * dz;
      worst = d2 > worst ? d2 : worst;
    }
    block_worst_[first / kBlockSlots] = worst;
  });
  for (double worst : block_worst_)
    if (worst > limit) return true;
  return false;
}

bool PairList::still_complete(const double* x, const double* y, const double* z, WorkerPool* pool) const {
  if (!moved_beyond_half_skin(x, y, z, pool)) return true;
  const double* rx = cells_.sorted_x().data();
  const double* ry = cells_.sorted_y().data();
  const double* rz = cells_.sorted_z().data();
  const double* r = cells_.sorted_radius().data();
  const double depth = cells_.depth(), half_depth = 0.5 * depth, limit = 0.25 * skin_ * skin_;
  const size_t n = size();
  const auto separation2 = [&](const double* px, const double* py, const double* pz, std::uint32_t i, const double* qx,
                               const double* qy, const double* qz, std::uint32_t j) {
    const double dx = qx[j] - px[i], dz = qz[j] - pz[i];
    double dy = qy[j] - py[i];
    dy += (dy < -half_depth ? depth : 0.0) - (dy > half_depth ? depth : 0.0);  // minimum image
    return dx * dx + dy * dy + dz * dz;
  };
  // The far slots, from the blocks moved_beyond_half_skin() found them in.
  far_.clear();
  for (size_t b = 0; b < block_worst_.size(); ++b) {
    if (!(block_worst_[b] > limit)) continue;
    for (size_t s = b * kBlockSlots, end = std::min(n, s + kBlockSlots); s < end; ++s)
      if (separation2(rx, ry, rz, std::uint32_t(s), x, y, z, std::uint32_t(s)) > limit) far_.push_back(std::uint32_t(s));
    if (far_.size() > kMaxFarSlots) return false;
  }
  // A touching pair of far slot i and slot j that i's row does not hold.
  const auto missing = [&](std::uint32_t i, std::uint32_t j) {
    if (j == i || !(listed_[i] | listed_[j])) return false;
    const double reach = r[i] + r[j];
    if (!(separation2(x, y, z, i, x, y, z, j) < reach * reach)) return false;
    const std::uint32_t* row = neighbour_.data();
    return std::find(row + start_[i], row + start_[i + 1], j) == row + start_[i + 1];
  };
  for (std::uint32_t i : far_) {
    bool found = false;
    cells_.for_each_slot_around(x[i], y[i], z[i], [&](std::uint32_t j) { found |= missing(i, j); });
    for (std::uint32_t j : far_) found |= missing(i, j);
    if (found) return false;
  }
  return true;
}

}  // namespace granflow
