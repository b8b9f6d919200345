// Stability under random boundary commands (a first part of issue 4's
// stability suite): a small coupled silo with a plate section and a slot gets
// a random sequence of orifice open/close and plate speed commands for 40 tau.
// At every check: no non-finite field, phi in [0, 0.74], every particle inside
// the container (or counted as discharged), the count conserved, and no
// particle discharged while the orifice stays closed.
#include <gtest/gtest.h>

#include <cmath>

#include "model/coupled_model.hh"
#include "model/packing/packing_generator.hh"
#include "random_boundary_run.hh"
#include "scenes.hh"

namespace granflow {
namespace {

TEST(RandomCommands, InvariantsHoldUnderACommandSequence) {
  Scene s = test::column(30.0, 18.0, 2.5, 0.5);
  s.container.depth = 4.0;
  s.orifice = {10.0, 5.0, false};
  s.push = {18.0, 30.0, 0.0, 6.0};
  CoupledModel model(s, generate_packing(packing_request(s)));
  const size_t initial = model.particles().size();
  model.relax_to_equilibrium();
  std::uint64_t state = 2024;
  auto uniform = [&] {  // splitmix64 in [0, 1)
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  bool open = false;
  int closed_intervals = 1;  // closed since before t = 0
  long commands = 0;
  for (double t = 0.5; t <= 40.0; t += 0.5) {
    if (uniform() < 0.3) {
      const bool now_open = uniform() < 0.5;
      if (now_open != open) closed_intervals = 0;
      open = now_open;
      model.set_orifice_open(open);
      ++commands;
    }
    if (uniform() < 0.3) {
      model.set_push_speed(0.5 * (uniform() - 0.3));  // -0.15 .. 0.35 d/tau
      ++commands;
    }
    const long discharged_before = model.discharged();
    ASSERT_NO_THROW(model.advance_to(t)) << "t = " << t;
    const ContinuumSolver& c = model.continuum();
    for (double v : c.node_velocity()) ASSERT_TRUE(std::isfinite(v)) << "t = " << t;
    for (double v : c.stress()) ASSERT_TRUE(std::isfinite(v)) << "t = " << t;
    for (double p : c.phi()) ASSERT_TRUE(p >= 0.0 && p <= 0.74) << "phi " << p << " at t = " << t;
    const Particles& p = model.particles();
    ASSERT_EQ(p.size() + size_t(model.discharged()), initial) << "t = " << t;
    for (size_t n = 0; n < p.size(); ++n) {
      ASSERT_TRUE(p.x[n] >= 0 && p.x[n] <= s.container.width && p.z[n] >= 0 && std::isfinite(p.y[n]))
          << "particle " << p.id[n] << " at (" << p.x[n] << ", " << p.z[n] << "), t = " << t;
      ASSERT_LE(p.z[n], s.container.height) << "t = " << t;
    }
    // Closed for a whole interval after a closed one: nothing can leave (a
    // particle already below the base is removed at the first discrete step).
    if (!open && closed_intervals >= 1) {
      EXPECT_EQ(model.discharged(), discharged_before) << "t = " << t;
    }
    closed_intervals = open ? 0 : closed_intervals + 1;
  }
  std::printf("%ld commands over 40 tau: %ld discharged, plate at %.2f d, %ld discrete steps, max overlap %.3f d\n",
              commands, model.discharged(), model.continuum().plate_height(), model.discrete_steps(),
              model.max_overlap());
  EXPECT_GT(commands, 10);
  EXPECT_GT(model.discharged(), 0);
  // phi in [0, 0.74] above holds by the clamps; what they changed is bounded
  // here (clamp_tally.hh). The feedback caps up to 2.3 % of the solid at once
  // (measured; the surface row, as in an ordinary drainage, test_clamps), and
  // a plate moving up to 0.35 d/tau lifts the particles on it (largest
  // correction 0.65 d). Bounds: about twice the measured figures.
  const ClampTally clamps = model.clamps();
  const double solid = model.continuum().total_mass() / kSolidDensity;
  std::printf("clamps: phi capped %.3g d^3 by the transport, %.3g by the feedback (most at once %.3g, solid now "
              "%.1f d^3), floored %.3g, stranded %.3g; %ld particle advections stopped at a wall (largest %.3g d)\n",
              clamps.phi.capped, clamps.phi.feedback_capped, clamps.phi.feedback_capped_largest, solid,
              clamps.phi.floored, clamps.phi.stranded, clamps.particles.pushed_inside, clamps.particles.largest_push);
  EXPECT_LT(clamps.phi.feedback_capped_largest, 0.05 * solid);
  EXPECT_LT(clamps.particles.largest_push, 1.3);
}

TEST(RandomCommands, FiftyThousandStepsOfBoundaryChangesStayBounded) {
  // The short version of the stability suite's long run (tests/stress runs 1e6
  // steps): orifice toggles, plate speed steps, reversals, stops and jumps,
  // with recycling; every check of random_boundary_run.hh after every step.
  const test::RandomRunReport r = test::random_boundary_run(50000, 2026);
  std::printf("%s\n", test::describe(r).c_str());
  EXPECT_EQ(r.failure, "");
  EXPECT_EQ(r.steps, 50000);
  EXPECT_GT(r.orifice_toggles, 5);
  EXPECT_GT(r.jumps, 2);
  EXPECT_LT(r.min_speed_cmd, 0.0);
  EXPECT_GT(r.max_speed_cmd, 0.0);
  EXPECT_GT(r.discharged, 0);
  EXPECT_GT(r.max_plate, 1.0);
  // The bounds under the random commands (clamp_tally.hh), twice what the run
  // measured (printed above): the feedback capped at most 4.8 % of the solid
  // at once (the surface row and the plate's partly solid cells), and the
  // plate, jumping to 1 d/tau, lifted a particle by 0.67 d at most.
  EXPECT_LT(r.clamps.phi.feedback_capped_largest, 0.10 * r.solid);
  EXPECT_LT(r.clamps.particles.largest_push, 1.35);
}

}  // namespace
}  // namespace granflow
