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
  /// Adaptive interval (the default): a discrete step once the overlap the
  /// deformation accumulated since the last one can create in some material
  /// cell, |sym grad D| d (cell_strain.hh), reaches this, d (0: not used).
  /// A rigid motion creates none, however far it goes. 0.2 (issue 11, from
  /// 0.05): a quarter of the discrete steps, 1.5x faster on silo_seed, the DEM
  /// guard better at 6 d and within its bounds elsewhere (docs/benchmarks.md).
  double max_strain_overlap = 0.2;
  /// ... or once the largest continuum displacement accumulated at a node
  /// (sum of u dt) reaches this, d (a bound on how far the particles are
  /// carried by one interpolated displacement; 0.2 with max_strain_overlap = 0
  /// is the trigger before issue 11).
  double max_displacement = 2.0;
  /// Fixed interval instead: a discrete step every this many continuum steps
  /// (0 = adaptive; the seed used 250).
  int fixed_interval = 0;
  /// Longest interval between discrete steps even at rest, tau (keeps phi and
  /// the surface fresh in slow flow).
  double max_interval = 5.0;
  double relaxation = 0.8;  ///< a: fraction of each overlap removed per sweep (spot model: 0.8)
  int sweeps = 5;           ///< relaxation sweeps per discrete step
  /// Skip the particles' work where it does nothing: only particles in cells
  /// whose strain accumulated since they were last relaxed, times d, exceeds
  /// relax_strain_overlap, and in the cells around those (one cell), are
  /// relaxed; of the others, those whose mean speed over the interval
  /// (accumulated displacement / interval) is below rest_speed are not advected
  /// either (plug flow is advected, rest is left alone). false: every particle
  /// is advected and relaxed at every discrete step.
  bool skip_rest = true;
  /// d. 0.02 (issue 11, from 0.005): under the nonlocal rheology the flow
  /// matches relaxing every particle (silo_w40: FWHM of -v_z 3.99 / 8.02 /
  /// 13.96 d at z = 0.5 / 5.5 / 10.5 against 3.99 / 8.03 / 14.10 with
  /// skip_rest = false; 0.05 narrows the upper two to 7.88 / 13.77), silo_seed
  /// 1.3x faster. (Under the local rheology 0.01 narrowed the upper zone from
  /// 13.4 to 11.2 d.)
  double relax_strain_overlap = 0.02;
  double rest_speed = 0.005;  ///< d / tau (a tenth of the seed's push speed)
  /// Discharged particles are put back on the free surface (a run without end).
  bool recycle = false;
  int recycle_seed = 1;  ///< PRNG seed of the recycling positions (>= 0)
  /// Weight (0..1) of the level-set nudge toward the pile surface per discrete step.
  double surface_nudge = 0.5;
  /// Standard deviation of the coarse graining of the deposited phi along x, d
  /// (coarse_graining.hh): a width in particle diameters, so with the default 1 d
  /// no pass where the cells are coarser than h = 2, one at 1.25, 3 at 0.833,
  /// where a cell holds ~6 particle centres. 0: the cloud-in-cell deposit as
  /// it is. 1.75 (one pass at h = 2.5) lowers the stress error but narrows
  /// the upper flowing zone (docs/benchmarks.md, "Coarse graining of phi").
  double phi_smoothing = 1.0;
};

}  // namespace granflow
