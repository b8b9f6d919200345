// Damping of the initial equilibrium's dynamic relaxation, adapted each step
// to the mode the remaining motion is made of (Underwood's adaptive dynamic
// relaxation). Over one pseudo-time step the nodal velocity v moves the
// material, and the net nodal force changes by f_after - f_before = -dt K v
// (gravity cancels), so the Rayleigh quotient of that motion is
//
//   omega^2 = (v . K v) / (v . M v) = -(v . (f_after - f_before)) / (dt v . M v),
//
// M the lumped nodal mass. (The force also holds the viscous stress of the
// elastic damping, which follows the rate one step behind; at elastic_damping
// 0, 0.3 and 0.6 the damping at step 200 of silo_w40 was 0.0667, 0.0662 and
// 0.0663.) The relaxation multiplies the velocity by
// 1 - omega dt each step: half of critical damping (2 omega dt) for that
// mode, because the quotient of a mixed motion lies above its slowest mode,
// which a critical damping of the quotient would overdamp. A fixed estimate
// of the slowest mode (the fill's vertical P mode, the lateral shear across
// the width) overdamped narrow silos (silo_w40: 1790 steps against 277) and
// fine grids (silo_seed at h = 1.25: 18537 against 1060).
#pragma once

#include <vector>

namespace granflow {

class EquilibriumDamping {
 public:
  /// Factor of the step: velocity *= 1 - damping(). None (0) before the first
  /// positive quotient (the first step's: there is no motion before it).
  double damping() const { return damping_; }

  /// After the velocity update of a step: the quotient of the motion stored by
  /// remember() against the net force now (3 per node, m g) and the nodal mass
  /// (m); dt the step, tau. Keeps the last damping when there is no motion or
  /// the quotient is not positive (plastic flow can make the force change
  /// along v). Clamped to [1e-4, 0.5].
  void update(const std::vector<double>& force, const std::vector<double>& mass, double dt);

  /// After the constraints of a step: the velocity (3 per node, d/tau) that
  /// will move the material, and the force (m g) it starts from.
  void remember(const std::vector<double>& velocity, const std::vector<double>& force);

 private:
  double damping_ = 0.0;
  std::vector<double> velocity_;  ///< the last step's velocity after the constraints, d/tau
  std::vector<double> force_;     ///< the net force before it, m g
};

}  // namespace granflow
