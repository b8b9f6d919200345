// Particles above the free surface fall under gravity and land on the pile
// (issue 12 item 4; model/discrete/free_fall.hh): the ballistic interval
// against z0 - g t^2 / 2, the landing height on a known level set, and a
// particle released over a settled pile in the coupled model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/coupled_model.hh"
#include "model/discrete/free_fall.hh"
#include "model/packing/packing_generator.hh"
#include "scenes.hh"

namespace granflow {
namespace {

TEST(FreeFall, IntervalsOfAnyLengthFollowTheBallisticPathAndLandWhereTheyTouch) {
  // Landing at z = 10.5; intervals of uneven length.
  const double z0 = 30.0, g = 1.0, landing_z = 10.5;
  double z = z0, speed = 0, t = 0;
  const double intervals[] = {0.07, 0.31, 0.13, 0.5, 0.02, 0.9};
  for (int n = 0;; ++n) {
    ASSERT_LT(n, 1000) << "never landed";
    const double dt = intervals[n % 6];
    const FallResult f = fall_through_interval(z, speed, dt, g, landing_z);
    if (f.landed) {
      EXPECT_EQ(f.z, landing_z);
      EXPECT_EQ(f.speed, 0.0);
      EXPECT_GT(z - (speed * dt + 0.5 * g * dt * dt), -1e300);
      EXPECT_LE(z - (speed * dt + 0.5 * g * dt * dt), landing_z);  // only when the fall reaches it
      break;
    }
    t += dt, z = f.z, speed = f.speed;
    ASSERT_NEAR(z, z0 - 0.5 * g * t * t, 1e-9) << "t = " << t;
    ASSERT_NEAR(speed, g * t, 1e-12);
  }
  // Nothing below: it keeps falling.
  EXPECT_FALSE(fall_through_interval(5.0, 0.0, 10.0, g).landed);
}

TEST(FreeFall, LandsWhereItFirstTouchesACarriedParticleBelow) {
  Particles p;
  p.add(5.0, 2.0, 3.0, 1.0, 0);  // carried
  p.add(5.2, 2.0, 1.0, 1.0, 1);  // carried, lower: the upper one is hit first
  p.add(5.0, 2.0, 6.0, 1.0, 2);  // not carried (itself falling): ignored
  p.add(5.0, 3.9, 2.5, 1.2, 3);  // carried, across the periodic y boundary (depth 4)
  LandingSurface landing(12.0, 4.0, 1.2);
  landing.build(p, {1, 1, 0, 1});
  // Over particle 0, 0.6 d off in x: 3 + sqrt(1 - 0.36).
  EXPECT_NEAR(landing.landing_height(p, 5.6, 2.0, 10.0, 1.0), 3.8, 1e-12);
  // Periodic y: (5, 0.1) is 0.2 d from particle 3 (contact 1.1): 2.5 + sqrt(1.21 - 0.04).
  EXPECT_NEAR(landing.landing_height(p, 5.0, 0.1, 10.0, 1.0), 2.5 + std::sqrt(1.17), 1e-12);
  // Out of reach of all: -inf; below z_top only.
  EXPECT_EQ(landing.landing_height(p, 9.0, 2.0, 10.0, 1.0), -std::numeric_limits<double>::infinity());
  EXPECT_NEAR(landing.landing_height(p, 5.6, 2.0, 2.9, 1.0), 1.0 + std::sqrt(1 - 0.16), 1e-12);
}

/// A closed silo 20 x 4 x 24 d filled to 16 d with a generated packing, and
/// one more particle (diameter 1) released at rest at (10, 2, release_z).
struct PileWithDrop {
  Scene scene;
  Particles particles;
  std::int64_t drop_id = 0;
};

PileWithDrop pile_with_drop(double release_z) {
  PileWithDrop p;
  p.scene = test::column(20.0, 16.0, 2.5, 0.5);
  p.scene.container.depth = 4.0;
  p.scene.orifice.open = false;
  p.scene.discrete.max_interval = 0.25;  // a pile at rest is otherwise looked at every 5 tau: see the fall
  p.particles = generate_packing(packing_request(p.scene));
  for (std::int64_t id : p.particles.id) p.drop_id = std::max(p.drop_id, id + 1);
  p.particles.add(10.0, 2.0, release_z, 1.0, p.drop_id);
  return p;
}

size_t index_of(const Particles& p, std::int64_t id) {
  return size_t(std::find(p.id.begin(), p.id.end(), id) - p.id.begin());
}

TEST(FreeFall, AParticleReleasedAboveThePileFallsWithGAndLandsOnIt) {
  const double release_z = 22.0;
  PileWithDrop drop = pile_with_drop(release_z);
  double pile_top = 0;
  for (size_t n = 0; n + 1 < drop.particles.size(); ++n) pile_top = std::max(pile_top, drop.particles.z[n]);
  ASSERT_GT(release_z - pile_top, 4.0);
  CoupledModel model(drop.scene, drop.particles);
  model.relax_to_equilibrium();
  const double g = drop.scene.physics.gravity;
  int falling_steps = 0;
  long seen = model.discrete_steps();
  double last_z = release_z;
  while (model.time() < 10.0) {
    model.step();
    if (model.discrete_steps() == seen) continue;
    seen = model.discrete_steps();
    const double z = model.particles().z[index_of(model.particles(), drop.drop_id)];
    const double t = model.time(), ballistic = release_z - 0.5 * g * t * t;
    if (z > ballistic + 1e-6) {  // no longer falling freely: it has landed
      EXPECT_LT(last_z - z, last_z - ballistic) << "t = " << t;  // stopped above where free fall would be
      break;
    }
    ASSERT_NEAR(z, ballistic, 1e-6) << "t = " << t;
    ++falling_steps, last_z = z;
  }
  EXPECT_GE(falling_steps, 1);
  model.advance_to(10.0);
  // On the pile: touching a particle below it, not hovering and not sunk in.
  const Particles& p = model.particles();
  const size_t k = index_of(p, drop.drop_id);
  double closest = 1e9, below = -1;
  for (size_t n = 0; n < p.size(); ++n) {
    if (n == k) continue;
    double dy = std::abs(p.y[n] - p.y[k]);
    dy = std::min(dy, drop.scene.container.depth - dy);
    const double dist = std::hypot(p.x[n] - p.x[k], dy, p.z[n] - p.z[k]);
    if (dist < closest) closest = dist, below = p.z[k] - p.z[n];
  }
  std::printf("released at %.1f d over a pile topped at %.2f d: %d free-fall discrete steps; at rest at z = %.3f d, "
              "nearest particle %.3f d away, %.3f d below it\n",
              release_z, pile_top, falling_steps, p.z[k], closest, below);
  EXPECT_LT(p.z[k], pile_top + 1.2);
  EXPECT_GT(closest, 0.85);
  EXPECT_LT(closest, 1.1);
  EXPECT_GT(below, 0.0);
}

TEST(FreeFall, ARestoredRunFallsWithTheSameBits) {
  PileWithDrop drop = pile_with_drop(22.0);
  CoupledModel first(drop.scene, drop.particles);
  first.relax_to_equilibrium();
  first.advance_to(1.5);  // mid-fall: the fall speed is state
  const ModelState mid = first.capture();
  first.advance_to(3.0);
  CoupledModel second(drop.scene, drop.particles);
  second.restore(mid);
  second.advance_to(3.0);
  const size_t a = index_of(first.particles(), drop.drop_id), b = index_of(second.particles(), drop.drop_id);
  EXPECT_EQ(first.particles().z[a], second.particles().z[b]);
  EXPECT_EQ(first.particles().z, second.particles().z);
}

}  // namespace
}  // namespace granflow
