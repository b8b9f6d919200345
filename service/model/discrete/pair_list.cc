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
  // The rows of the listed slots, block by block (each block its own buffer, so
  // any thread count gives the same rows): the near slots of the cell list,
  // sorted by particle index (key = index << 32 | slot; an insertion sort, rows
  // are ~10 long).
  const size_t blocks = (n + kBlockSlots - 1) / kBlockSlots;
  block_rows_.resize(blocks);
  start_.resize(n + 1);
  for_ranges(pool, n, kBlockSlots, [&](size_t first, size_t end) {
    std::vector<std::uint32_t>& rows = block_rows_[first / kBlockSlots];
    rows.clear();
    std::vector<std::uint32_t> row;
    std::vector<std::uint64_t> key;
    for (size_t s = first; s < end; ++s) {
      if (!listed_[s]) {
        start_[s + 1] = 0;
        continue;
      }
      row.clear();
      cells_.near_slots(std::uint32_t(s), skin_, row);
      key.resize(row.size());
      for (size_t k = 0; k < row.size(); ++k) {
        const std::uint64_t item = std::uint64_t(cells_.index(row[k])) << 32 | row[k];
        size_t m = k;
        for (; m > 0 && key[m - 1] > item; --m) key[m] = key[m - 1];
        key[m] = item;
      }
      for (std::uint64_t item : key) rows.push_back(std::uint32_t(item));
      start_[s + 1] = std::uint32_t(key.size());  // the row's length until the prefix sum
    }
  });
  start_[0] = 0;
  for (size_t s = 0; s < n; ++s) start_[s + 1] += start_[s];
  neighbour_.resize(start_[n]);
  for_ranges(pool, n, kBlockSlots, [&](size_t first, size_t) {
    const std::vector<std::uint32_t>& rows = block_rows_[first / kBlockSlots];
    std::copy(rows.begin(), rows.end(), neighbour_.begin() + start_[first]);
  });
  ref_id_.resize(n);
  for (size_t s = 0; s < n; ++s) ref_id_[s] = p.id[cells_.index(s)];
  ++builds_;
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

}  // namespace granflow
