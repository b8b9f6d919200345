// PairList: the relaxation's neighbour list with a skin (a Verlet list;
// DESIGN.md §3 "Discrete", issue 11).
//
// Built from a CellList whose bins are at least (largest diameter + skin)
// wide, it holds for every particle the others within
//   |x_j - x_i| < r_i + r_j + skin      (y: minimum image)
// at the build positions (the reference). As long as no particle has moved
// more than skin / 2 from its reference position, two particles that touch
// were closer than r_i + r_j + skin at the build, so every touching pair is in
// the list: it serves every sweep of a relaxation and the discrete steps after
// it until some particle has moved half the skin (the LAMMPS / HOOMD rule,
// moved_beyond_half_skin()). Only pairs with at least one listed particle are
// kept (build()'s mask: the particles being relaxed); a list built for other
// particles (count or ids differ: removed, recycled) or for fewer listed ones
// is rebuilt (matches()).
//
// Storage: slots in cell order (the cell list's bin order, so a slot's
// neighbours are close in memory); the neighbours of slot s are
// neighbour(start(s)) .. neighbour(start(s + 1) - 1), slots again. The list is
// full (a pair appears under both particles), so a Jacobi sweep gathers: each
// particle sums its own push, nothing is scattered. Within a row the
// neighbours are sorted by particle index, so the order of every such sum, and
// with it its bits, does not depend on when the list was built (a restart from
// a checkpoint rebuilds the list at another time and must continue with the
// same bits).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "model/discrete/cell_list.hh"
#include "model/discrete/particles.hh"
#include "model/worker_pool.hh"

namespace granflow {

class PairList {
 public:
  /// Container cross-section (width x, periodic depth y), d, and the skin, d (>= 0).
  PairList(double width, double depth, double skin);

  /// Lists the pairs of p within contact distance + skin of which at least one
  /// particle is listed (listed: empty = all, else one flag per particle); p's
  /// positions become the reference. On one thread (pool null or of one
  /// thread) the pairs are found once each (a half list) and transposed into
  /// the rows; on more, each row is found on its own (CellList::near_rows(),
  /// every pair of two listed particles tested from both sides) by blocks of
  /// slots on the pool. Both give the same start_ and neighbour_ arrays.
  void build(const Particles& p, std::span<const std::uint8_t> listed = {}, WorkerPool* pool = nullptr);

  /// The list was built for these particles (same count, same id in every
  /// slot) and every particle flagged in `listed` (empty: all) was listed.
  bool matches(const Particles& p, std::span<const std::uint8_t> listed = {}) const;
  /// Some slot's position (slot arrays x, y, z, y minimum image) is more than
  /// skin / 2 from its reference: the list may miss a touching pair.
  /// On `pool` (null: the calling thread).
  bool moved_beyond_half_skin(const double* x, const double* y, const double* z, WorkerPool* pool = nullptr) const;
  /// Every touching pair (r_i + r_j > |x_j - x_i|, the relaxation's test) with
  /// a listed particle is in the list at the slot positions x, y, z. A pair of
  /// two slots that moved at most skin / 2 each is (the LAMMPS / HOOMD rule);
  /// when some moved farther (the far slots, at most kMaxFarSlots: a sweep
  /// often moves only a few particles that far), each one's touching partners
  /// are looked up: those around its position in the built bins (a partner
  /// that moved at most skin / 2 is binned within one bin edge of it) and the
  /// other far slots. Exact either way; false means rebuild.
  bool still_complete(const double* x, const double* y, const double* z, WorkerPool* pool = nullptr) const;
  /// Most far slots still_complete() looks up before it asks for a rebuild.
  static constexpr size_t kMaxFarSlots = 512;

  double skin() const { return skin_; }
  size_t size() const { return cells_.size(); }
  /// Particle index of slot s.
  size_t index(size_t slot) const { return cells_.index(slot); }
  /// Row s of the neighbour list: entries start(s) .. start(s + 1) - 1.
  const std::uint32_t* starts() const { return start_.data(); }
  /// Neighbour slots, row after row.
  const std::uint32_t* neighbours() const { return neighbour_.data(); }
  /// Pairs listed (each once), and builds since construction.
  size_t pairs() const { return neighbour_.size() / 2; }
  long builds() const { return builds_; }

 private:
  double skin_;
  CellList cells_;
  std::vector<std::uint32_t> start_;      ///< row starts, size() + 1
  std::vector<std::uint32_t> neighbour_;  ///< neighbour slots, rows sorted by particle index
  std::vector<std::uint32_t> half_i_, half_j_;  ///< scratch of build(): the pairs once
  std::vector<std::uint32_t> cursor_;           ///< scratch of build(): next free entry per row
  std::vector<std::uint32_t> unsorted_;         ///< scratch of build(): the rows before sorting
  std::vector<std::vector<std::uint32_t>> block_rows_;  ///< scratch of a pooled build(): rows per block of slots
  std::vector<size_t> block_entries_;                    ///< scratch of a pooled build(): entries per block
  std::vector<std::vector<std::uint64_t>> block_keys_;  ///< scratch of a pooled build(): sort keys per block
  std::vector<std::int64_t> ref_id_;      ///< id per slot at the build
  std::vector<std::uint8_t> listed_;      ///< per slot: its pairs are listed
  std::vector<std::uint8_t> bin_flag_;    ///< scratch of build(): bins holding a listed slot
  mutable std::vector<double> block_worst_;  ///< scratch of moved_beyond_half_skin(): per block of slots, d^2
  mutable std::vector<std::uint32_t> far_;   ///< scratch of still_complete(): slots moved beyond skin / 2
  static constexpr size_t kBlockSlots = 512;
  bool all_listed_ = false;               ///< the last build listed every particle

  /// build()'s two ways to the rows (start_, neighbour_) from the built cell list.
  void build_rows_from_half_list();
  void build_rows_on(WorkerPool& pool);
  long builds_ = 0;
};

}  // namespace granflow
