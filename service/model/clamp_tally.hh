// ClampTally: what the model's bounds changed since t = 0 (issue 14). Each
// bound keeps a state valid by changing it (phi capped at the densest packing
// or floored at 0, a particle stopped at a wall), so instead of hiding the
// change it is counted here, reported in the run summary and in Status, and
// asserted by the tests (zero, or below a stated bound, in ordinary scenes).
//
// The continuum's part lives in ContinuumState (checkpointed with it), the
// particles' part in the coupled model; CoupledModel::clamps() joins them.
#pragma once

#include <algorithm>

namespace granflow {

/// What the packing-fraction bounds of the continuum changed, solid volume in
/// d^3 (times rho_s = 6/pi for mass, m), cumulative since t = 0.
struct PhiClampTally {
  /// Removed by capping phi at phi_max in the transport where the excess had
  /// nowhere to go (the top row): lost from the continuum's mass.
  double capped = 0;
  /// Removed by capping the feedback from the particles (deposited solid /
  /// fill above phi_max), summed over the feedbacks: the continuum then holds
  /// less than the particles until the next feedback (not a loss that grows:
  /// each feedback starts again from the particles). Measured: the surface
  /// row, where the one-cell deposition kernel spreads the top layer over a
  /// cell the level set fills only partly.
  double feedback_capped = 0;
  double feedback_capped_largest = 0;  ///< the most one feedback capped, d^3
  /// Added by flooring phi at 0 in the transport: a cell that gave more than
  /// it held (its faces carry the upwind phi times their wetted part), mostly
  /// as the surface leaves it.
  double floored = 0;
  /// Left in cells whose fill the level set took to 0 during a step: that
  /// solid leaves the continuum's mass with the cell.
  double stranded = 0;
  long capped_cells = 0;  ///< cell updates that were capped (transport and feedback)
};

/// Adds one step's tally to a running one.
inline void add_to(PhiClampTally& total, const PhiClampTally& step) {
  total.capped += step.capped;
  total.feedback_capped += step.feedback_capped;
  total.feedback_capped_largest = std::max(total.feedback_capped_largest, step.feedback_capped_largest);
  total.floored += step.floored;
  total.stranded += step.stranded;
  total.capped_cells += step.capped_cells;
}

/// What the container bounds of the particles changed, cumulative since t = 0.
struct ParticleClampTally {
  /// Advections stopped at a side wall, the base or the plate top (the
  /// interpolated displacement would have carried the centre past the wall
  /// minus a radius).
  long pushed_inside = 0;
  double largest_push = 0;  ///< largest such correction, d
  double total_push = 0;    ///< sum of the corrections, d
};

/// Both, as reported.
struct ClampTally {
  PhiClampTally phi;
  ParticleClampTally particles;
};

}  // namespace granflow
