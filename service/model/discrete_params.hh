// DiscreteParams: the scene's parameters of the discrete half of the model
// (DESIGN.md §3 "Discrete"): when a discrete step happens, how particles are
// relaxed, what is skipped, and what happens to discharged particles.
#pragma once

#include <cstdint>

namespace granflow {

struct DiscreteParams {
  /// Run the particles (the coupled model); false: the continuum alone, with
  /// phi from material.phi / phi_profile.
  bool enabled = true;
  /// Adaptive interval (the default): a discrete step once the largest
  /// continuum displacement accumulated at a node (sum of u dt) reaches this, d.
  double max_displacement = 0.2;
  /// Fixed interval instead: a discrete step every this many continuum steps
  /// (0 = adaptive; the seed used 250).
  int fixed_interval = 0;
  /// Longest interval between discrete steps even at rest, tau (keeps phi and
  /// the surface fresh in slow flow).
  double max_interval = 5.0;
  double relaxation = 0.8;  ///< a: fraction of each overlap removed per sweep (spot model: 0.8)
  int sweeps = 5;           ///< relaxation sweeps per discrete step
  /// Skip particles at rest: a particle whose mean speed over the interval
  /// (accumulated displacement / interval) is below rest_speed and whose cell
  /// did not flow plastically during the interval is neither advected nor relaxed.
  bool skip_rest = true;
  double rest_speed = 0.005;  ///< d / tau (a tenth of the seed's push speed)
  /// Discharged particles are put back on the free surface (a run without end).
  bool recycle = false;
  int recycle_seed = 1;  ///< PRNG seed of the recycling positions (>= 0)
  /// Weight (0..1) of the level-set nudge toward the pile surface per discrete step.
  double surface_nudge = 0.5;
};

}  // namespace granflow
