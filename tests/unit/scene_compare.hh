// expect_same_scene: compares two Scenes member by member (all but `source`),
// listing each member by hand so the check does not depend on scene_keys().
#pragma once

#include <gtest/gtest.h>

#include "model/scene.hh"

namespace granflow::test {

inline void expect_same_scene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.container.width, b.container.width);
  EXPECT_EQ(a.container.depth, b.container.depth);
  EXPECT_EQ(a.container.height, b.container.height);
  EXPECT_EQ(a.grid.h, b.grid.h);
  EXPECT_EQ(a.grid.y_layers, b.grid.y_layers);
  EXPECT_EQ(a.material.fill_height, b.material.fill_height);
  EXPECT_EQ(a.material.phi, b.material.phi);
  EXPECT_EQ(a.material.phi_profile, b.material.phi_profile);
  EXPECT_EQ(a.material.bulk_modulus, b.material.bulk_modulus);
  EXPECT_EQ(a.material.shear_modulus, b.material.shear_modulus);
  EXPECT_EQ(a.material.rheology, b.material.rheology);
  EXPECT_EQ(a.yield.mu_0, b.yield.mu_0);
  EXPECT_EQ(a.yield.beta, b.yield.beta);
  EXPECT_EQ(a.yield.phi_0, b.yield.phi_0);
  EXPECT_EQ(a.yield.mu_min, b.yield.mu_min);
  EXPECT_EQ(a.yield.mu_max, b.yield.mu_max);
  EXPECT_EQ(a.yield.phi_sep, b.yield.phi_sep);
  EXPECT_EQ(a.yield.rate_dependent, b.yield.rate_dependent);
  EXPECT_EQ(a.yield.mu_2, b.yield.mu_2);
  EXPECT_EQ(a.yield.inertial_i0, b.yield.inertial_i0);
  EXPECT_EQ(a.nonlocal.a, b.nonlocal.a);
  EXPECT_EQ(a.nonlocal.b, b.nonlocal.b);
  EXPECT_EQ(a.nonlocal.xi_max, b.nonlocal.xi_max);
  EXPECT_EQ(a.nonlocal.delta_mu, b.nonlocal.delta_mu);
  EXPECT_EQ(a.nonlocal.tolerance, b.nonlocal.tolerance);
  EXPECT_EQ(a.nonlocal.max_iterations, b.nonlocal.max_iterations);
  EXPECT_EQ(a.orifice.center, b.orifice.center);
  EXPECT_EQ(a.orifice.width, b.orifice.width);
  EXPECT_EQ(a.orifice.open, b.orifice.open);
  EXPECT_EQ(a.orifice.beverloo_k, b.orifice.beverloo_k);
  EXPECT_EQ(a.orifice.exit_cap, b.orifice.exit_cap);
  EXPECT_EQ(a.push.x_min, b.push.x_min);
  EXPECT_EQ(a.push.x_max, b.push.x_max);
  EXPECT_EQ(a.push.speed, b.push.speed);
  EXPECT_EQ(a.push.z_max, b.push.z_max);
  EXPECT_EQ(a.walls.mu, b.walls.mu);
  EXPECT_EQ(a.walls.base_mu, b.walls.base_mu);
  EXPECT_EQ(a.numerics.cfl, b.numerics.cfl);
  EXPECT_EQ(a.numerics.dt, b.numerics.dt);
  EXPECT_EQ(a.numerics.reinit_every, b.numerics.reinit_every);
  EXPECT_EQ(a.numerics.hourglass, b.numerics.hourglass);
  EXPECT_EQ(a.numerics.relax_tolerance, b.numerics.relax_tolerance);
  EXPECT_EQ(a.numerics.relax_max_steps, b.numerics.relax_max_steps);
  EXPECT_EQ(a.numerics.max_speed_factor, b.numerics.max_speed_factor);
  EXPECT_EQ(a.numerics.check_dt_limit, b.numerics.check_dt_limit);
  EXPECT_EQ(a.numerics.elastic_damping, b.numerics.elastic_damping);
  EXPECT_EQ(a.discrete.enabled, b.discrete.enabled);
  EXPECT_EQ(a.discrete.max_strain_overlap, b.discrete.max_strain_overlap);
  EXPECT_EQ(a.discrete.max_displacement, b.discrete.max_displacement);
  EXPECT_EQ(a.discrete.fixed_interval, b.discrete.fixed_interval);
  EXPECT_EQ(a.discrete.max_interval, b.discrete.max_interval);
  EXPECT_EQ(a.discrete.relaxation, b.discrete.relaxation);
  EXPECT_EQ(a.discrete.sweeps, b.discrete.sweeps);
  EXPECT_EQ(a.discrete.skip_rest, b.discrete.skip_rest);
  EXPECT_EQ(a.discrete.relax_strain_overlap, b.discrete.relax_strain_overlap);
  EXPECT_EQ(a.discrete.rest_speed, b.discrete.rest_speed);
  EXPECT_EQ(a.discrete.recycle, b.discrete.recycle);
  EXPECT_EQ(a.discrete.recycle_seed, b.discrete.recycle_seed);
  EXPECT_EQ(a.discrete.surface_nudge, b.discrete.surface_nudge);
  EXPECT_EQ(a.discrete.phi_smoothing, b.discrete.phi_smoothing);
  EXPECT_EQ(a.packing.source, b.packing.source);
  EXPECT_EQ(a.packing.seed, b.packing.seed);
  EXPECT_EQ(a.packing.diameter_min, b.packing.diameter_min);
  EXPECT_EQ(a.packing.diameter_max, b.packing.diameter_max);
  EXPECT_EQ(a.packing.friction, b.packing.friction);
  EXPECT_EQ(a.packing.settle_time, b.packing.settle_time);
  EXPECT_EQ(a.packing.cache, b.packing.cache);
  EXPECT_EQ(a.physics.gravity, b.physics.gravity);
}

}  // namespace granflow::test
