// Boundaries: the container's walls, base, slot orifice and pushed plate, and
// the constraints they put on the node velocities (DESIGN.md §3).
//
// Every wall is a bilateral constraint on the normal velocity (zero, or the
// plate's speed) and a local Coulomb criterion on the tangential traction,
// |sigma_t| <= mu_w (-sigma_nn), applied as a trial-stick update: the impulse
// that would stop the node's tangential motion relative to the wall is capped
// by mu_w times the normal impulse. Over the open slot the base holds nothing
// back but the free-fall arch: a base node's downward speed is capped by the
// speed of a fall from a semicircular arch spanning the slot (less Beverloo's
// empty annulus k d), averaged over the node's half-cells with the closed base
// counting zero, so the outflow varies smoothly with the slot width (never
// rounded to the grid) and does not depend on h.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "model/continuum/continuum_state.hh"
#include "model/grid.hh"
#include "model/scene.hh"

namespace granflow {

class Boundaries {
 public:
  Boundaries(const Grid& grid, const Scene& scene);

  /// Fraction of the base interval [x0, x1] that lies over the open slot and
  /// not under a raised plate, 0..1.
  double open_fraction(const ContinuumState& state, double x0, double x1) const;
  /// Open fraction of the base around node column i (its half-cell each side).
  double node_open_fraction(const ContinuumState& state, int i) const;
  /// Open fraction of the base face under cell column i.
  double face_open_fraction(const ContinuumState& state, int i) const;

  /// Fraction of [x0, x1] covered by the plate section (x_min..x_max), 0..1.
  double plate_coverage(double x0, double x1) const;
  bool has_plate() const { return push_.x_max > push_.x_min; }
  /// Fraction of cell (i, k) lying inside the plate at height z_p, 0..1.
  double cell_solid_fraction(int i, int k, double plate_height) const;

  /// Applies the wall, base and plate constraints to the trial node velocities.
  void constrain(ContinuumState& state) const;

  /// Per node: 1 where the node carries a wall constraint (its force includes
  /// a reaction): the side walls, the closed base, the plate. Kept until the
  /// orifice state or the plate height changes; not to be first called from
  /// two threads at once (it fills its cache).
  const std::vector<char>& constrained_nodes(const ContinuumState& state) const;

 private:
  /// One wall on one node: normal n (unit, pointing out of the material into
  /// the wall), wall velocity w, constraint weight s in 0..1, friction mu.
  /// Speed of fall from the free-fall arch at x over the slot, sqrt(g d):
  /// sqrt(2 g a(x)), a(x) the height of a semicircular arch of diameter
  /// width - beverloo_k d over the slot centre (0 outside it).
  double arch_speed(const ContinuumState& state, double x) const;
  /// Largest downward speed of base node i: the arch speed averaged over its
  /// half-cells, the closed base counting 0, sqrt(g d).
  double node_outflow_cap(const ContinuumState& state, int i) const;
  /// The base constraint on one base node: a wall where wholly closed, else
  /// the arch's outflow cap (plus friction on the closed part).
  void constrain_base_node(double closed, double outflow_cap, Eigen::Vector3d& u) const;
  static void apply_wall(Eigen::Vector3d& u, const Eigen::Vector3d& n, const Eigen::Vector3d& w, double s,
                         double mu);

  /// What the constraints of each node column i need from the base and the
  /// plate: a function of the orifice state and the plate height only, so
  /// recomputed when one of them changes (columns()).
  struct Columns {
    bool valid = false;
    bool orifice_open = false;
    double orifice_width = 0, plate_height = 0;  ///< the state they were computed for
    std::vector<double> node_open;     ///< node_open_fraction(i), 0..1
    std::vector<double> base_closed;   ///< 1 - node_open
    std::vector<double> outflow_cap;   ///< largest downward speed over the slot, sqrt(g d)
    std::vector<double> plate_cover;   ///< plate coverage of the node's half-cells, 0..1
    std::vector<char> constrained;     ///< per node: constrained (filled by constrained_nodes())
    bool constrained_valid = false;    ///< constrained is filled for this state
  };
  const Columns& columns(const ContinuumState& state) const;

  mutable Columns columns_;  ///< the cache of columns()
  Grid grid_;
  OrificeParams orifice_;
  PushParams push_;
  WallParams walls_;
  double gravity_;  ///< d / tau^2
};

}  // namespace granflow
