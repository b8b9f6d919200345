// Boundaries: the container's walls, base, slot orifice and pushed plate, and
// the constraints they put on the node velocities (DESIGN.md §3).
//
// Every wall is a bilateral constraint on the normal velocity (zero, or the
// plate's speed) and a local Coulomb criterion on the tangential traction,
// |sigma_t| <= mu_w (-sigma_nn), applied as a trial-stick update: the impulse
// that would stop the node's tangential motion relative to the wall is capped
// by mu_w times the normal impulse. A base node over the open orifice is free;
// a node partly over it is constrained by its closed fraction, so discharge
// varies smoothly with the slot width (which is never rounded to the grid).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "continuum_state.hh"
#include "grid.hh"
#include "scene.hh"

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

  /// True when node (i, k) carries any wall constraint (its force includes a reaction).
  bool is_constrained(const ContinuumState& state, int i, int k) const;

 private:
  /// One wall on one node: normal n (unit, pointing out of the material into
  /// the wall), wall velocity w, constraint weight s in 0..1, friction mu.
  static void apply_wall(Eigen::Vector3d& u, const Eigen::Vector3d& n, const Eigen::Vector3d& w, double s,
                         double mu);

  Grid grid_;
  OrificeParams orifice_;
  PushParams push_;
  WallParams walls_;
};

}  // namespace granflow
