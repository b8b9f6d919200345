// OverlapRelaxation: step 2 of the discrete step (DESIGN.md §3 "Discrete"),
// the spot model's relaxation of overlaps.
//
// One sweep measures every overlap at the current positions and then moves
// all particles at once (Jacobi: no displacement of the sweep is seen by
// another contact of the same sweep). The pairs come from a PairList with a
// skin (pair_list.hh), kept across sweeps and calls while it is valid; each
// particle gathers its own push over its row (no scatter), in cell order:
//   pair i, j overlapping by z = r_i + r_j - |x_j - x_i| > 0, normal
//   n = (x_j - x_i) / |x_j - x_i|:      dx_i -= (a z / 2) n,  dx_j += (a z / 2) n
//   wall overlapping particle i by z:   dx_i += a z n_wall  (n_wall into the container)
// so an isolated pair ends (1 - a) z apart from touching, and an isolated
// particle at a wall ends (1 - a) z into it. An active particle touching an
// inactive one is pushed by the whole a z, as by a wall (the inactive one does
// not move).
//
// Walls (WallGeometry): the side walls x = 0 and x = width; the base z = 0
// except where the particle centre is over the open slot (x0 < x < x1) or over
// a present plate (the plate replaces the base there); the slot edges are
// contact lines at (x0, z = 0) and (x1, z = 0), so a particle dropping
// through the slot is pushed off the edges, not through them. The plate is a
// rigid block x_min <= x <= x_max, z <= z_p: a particle whose centre is outside
// it touches its closest point (the top face from above, a side face from
// beside, the rounded edge near a corner) and is pushed away from that point;
// a particle whose centre is inside it is pushed out through the nearest of
// the top face and the side faces that are not against a container wall.
// All walls are straight along y, so contacts are computed in the x-z plane.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "model/discrete/pair_list.hh"
#include "model/discrete/particles.hh"
#include "model/worker_pool.hh"

namespace granflow {

/// The rigid boundaries seen by the particles, filled by the caller from its
/// boundary state. Lengths in d.
struct WallGeometry {
  double width = 0;            ///< container width: side walls at x = 0 and x = width
  double depth = 0;            ///< periodic depth in y
  bool orifice_open = false;   ///< the slot is open (otherwise the base is closed everywhere)
  double slot_x0 = 0;          ///< open part of the slot: x0 < x < x1 (ignored when closed)
  double slot_x1 = 0;
  bool plate_present = false;  ///< a rigid plate occupies x_min..x_max below its top z_p
  double plate_x_min = 0;
  double plate_x_max = 0;
  double plate_z = 0;          ///< plate top face z_p
};

/// Parameters of one relax() call.
struct RelaxationParams {
  double a = 0.8;          ///< fraction of each overlap removed per sweep (spot model: 0.8), 0 < a <= 1
  int sweeps = 10;         ///< at most this many sweeps
  double tolerance = 0.0;  ///< stop early once the largest overlap is <= this, d (0: do all sweeps)
  /// After the last sweep, a pass measures what it left (the report's
  /// max_overlap_after, badness_after). false: that pass is skipped when all
  /// the sweeps ran (those two are then NaN; measure() gives them on demand).
  bool measure_after = true;
};

/// What one relax() call did. Overlaps include the wall overlaps; contacts with
/// only inactive particles are not counted.
struct RelaxationReport {
  int sweeps = 0;                 ///< sweeps applied
  long contacts_before = 0;       ///< overlapping pairs + wall contacts before the first sweep
  double max_overlap_before = 0;  ///< largest overlap before the first sweep, d
  double max_overlap_after = 0;   ///< largest overlap after the last sweep, d (NaN: not measured)
  double badness_before = 0;      ///< sum of squared overlaps ("packing badness") before, d^2
  double badness_after = 0;       ///< the same after the last sweep, d^2 (NaN: not measured)
};

/// Overlap and badness of one configuration (no displacement).
struct OverlapMeasure {
  long contacts = 0;         ///< overlapping pairs + wall contacts
  double max_overlap = 0;    ///< d
  double badness = 0;        ///< sum of squared overlaps, d^2
};

class OverlapRelaxation {
 public:
  /// skin: the pair list's skin, d (results do not depend on it, only the cost).
  explicit OverlapRelaxation(const WallGeometry& walls, double skin = 0.3);

  /// Walls may move (plate, orifice) between calls; the cross-section must not.
  void set_walls(const WallGeometry& walls);
  const WallGeometry& walls() const { return walls_; }

  /// Relaxes p in place: up to params.sweeps Jacobi sweeps, y of the moved
  /// particles wrapped into [0, depth). active: empty (all active) or one flag
  /// per particle; inactive particles do not move but push active ones.
  RelaxationReport relax(Particles& p, const RelaxationParams& params, std::span<const std::uint8_t> active = {});

  /// Measures the overlaps of p (same counting as relax()) without moving it.
  OverlapMeasure measure(const Particles& p, std::span<const std::uint8_t> active = {});

  /// Runs the sweeps on `pool` (null: the calling thread), by blocks of slots
  /// fixed by the particle count, so the result has the same bits for any
  /// thread count.
  void set_pool(WorkerPool* pool) { pool_ = pool; }

  /// The pair list (its build count tells how often it was rebuilt).
  const PairList& pair_list() const { return pairs_; }

 private:
  /// Copies p (positions, radii) and the active flags into slot order,
  /// rebuilding the pair list first when it is not valid for p.
  void load(const Particles& p, std::span<const std::uint8_t> active);
  /// Writes the active slots' positions back to p.
  void store(Particles& p);
  /// One pass at the slot positions: measures overlaps and, when a > 0,
  /// gathers each active slot's Jacobi displacement into disp_*; block by
  /// block (kBlockSlots slots each), the measures added in block order.
  OverlapMeasure pass(double a);
  /// pass() for the slots of block b.
  OverlapMeasure pass_block(size_t b, double a);
  /// Calls task(first_slot, end_slot) for every block, on the pool.
  void for_slot_blocks(const std::function<void(size_t, size_t)>& task);
  static constexpr size_t kBlockSlots = 512;
  /// Calls push(z, nx, nz) for each wall a particle at (x, z) of radius r
  /// overlaps: overlap z > 0, d, and the unit normal (nx, nz) pointing away
  /// from the wall into the container (the direction it pushes).
  template <class Push>
  void wall_contacts(double x, double z, double r, Push&& push) const;

  WallGeometry walls_;
  PairList pairs_;
  std::vector<double> x_, y_, z_, r_;             ///< positions and radii per slot (cell order), d
  std::vector<double> disp_x_, disp_y_, disp_z_;  ///< displacement of the sweep per slot, d
  std::vector<std::uint8_t> slot_active_;         ///< active flag per slot
  std::vector<OverlapMeasure> block_measure_;     ///< per block of slots, of the last pass
  WorkerPool* pool_ = nullptr;                    ///< not owned; null: serial
};

}  // namespace granflow
