// The model's bounds as measured events (issue 14, model/clamp_tally.hh):
// phi is kept in [0, phi_max] and particles inside the container by changing
// the state, and every such change is counted.
//  - The continuum's solid volume balances exactly with the tally: what is in
//    the silo + what left through the slot + what the bounds removed - what
//    they added = what was there at t = 0 (to round-off), in a draining pile.
//  - A feedback that deposits more solid than phi_max holds is counted, with
//    the volume removed.
//  - Particles carried through a side wall by the continuum are counted as
//    stopped at it, with the size of the correction; on the worker pool with
//    the same bits.
//  - An ordinary coupled drainage moves (almost) nothing: the bounds stated
//    below hold.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <utility>

#include "model/coupled_model.hh"
#include "model/packing/packing_generator.hh"
#include "scenes.hh"

namespace granflow {
namespace {

/// Solid volume in the continuum, d^3 (total mass / rho_s).
double solid_volume(const ContinuumSolver& solver) { return solver.total_mass() / kSolidDensity; }

TEST(Clamps, ContinuumSolidVolumeBalancesWithTheTally) {
  Scene s = test::column(40.0, 30.0, 2.5, 0.5);
  s.orifice.center = 20.0;
  s.orifice.width = 6.0;
  ContinuumSolver solver(s);
  solver.relax_to_equilibrium();
  const double initial = solid_volume(solver);
  solver.set_orifice_open(true);
  solver.advance_to(3.0);
  const PhiClampTally& t = solver.state().phi_clamps;
  const double out = solver.discharged_mass() / kSolidDensity;
  const double now = solid_volume(solver);
  const double unexplained = initial - now - out - t.capped - t.stranded + t.floored;
  std::printf("solid %.4f -> %.4f d^3, out %.4f; tally: capped %.3g (%ld cells), floored %.3g, stranded %.4f; "
              "unexplained %.3g (%.2g of the initial)\n",
              initial, now, out, t.capped, t.capped_cells, t.floored, t.stranded, unexplained, unexplained / initial);
  EXPECT_GT(out, 0.0);
  EXPECT_LT(std::abs(unexplained), 1e-9 * initial);
  // Where the balance goes in a draining pile: the floor at 0 makes solid
  // (13.2 d^3, 0.73 % of the pile in 3 tau, measured), almost all of it in
  // cells the surface leaves: a face's flux carries the upwind phi times the
  // face's wetted part, so a partly filled cell at the surface of the crater
  // over the slot gives more than it holds, and is left at a negative solid
  // as its fill goes to 0. That is the 0.74 % "level set" error of
  // test_orifice's mass balance. The cap has nothing to do; the surface
  // strands almost nothing.
  EXPECT_GT(t.floored, 0.0);
  EXPECT_LT(t.floored, 0.01 * initial);
  EXPECT_LT(t.stranded, 1e-4 * initial);
  EXPECT_EQ(t.capped_cells, 0);
}

TEST(Clamps, FeedbackAbovePhiMaxIsCounted) {
  Scene s = test::column(10.0, 10.0, 2.5);
  ContinuumSolver solver(s);
  const Grid& g = solver.grid();
  std::vector<double> solid(g.cells(), 0.0);
  const size_t dense = g.cell(1, 0, 1), normal = g.cell(2, 0, 1);
  solid[dense] = 0.80;   // more than the densest packing holds
  solid[normal] = 0.60;
  const PhiClampTally before = solver.state().phi_clamps;
  EXPECT_EQ(before.capped_cells, 0);
  solver.set_packing_fraction(solid);
  const PhiClampTally& after = solver.state().phi_clamps;
  EXPECT_EQ(after.capped_cells, 1);
  EXPECT_NEAR(after.feedback_capped, (0.80 - 0.74) * g.cell_volume(), 1e-12);
  EXPECT_EQ(after.capped, 0.0);  // the transport's cap did nothing
  EXPECT_DOUBLE_EQ(solver.phi()[dense], 0.74);
  EXPECT_DOUBLE_EQ(solver.phi()[normal], 0.60);
}

/// A small coupled silo W 20 x 4, filled to 16 d, closed slot of 5 d.
Scene small_silo(bool open) {
  Scene s = test::column(20.0, 16.0, 2.5, 0.5);
  s.container.depth = 4.0;
  s.orifice.center = 10.0;
  s.orifice.width = 5.0;
  s.orifice.open = open;
  return s;
}

TEST(Clamps, ParticlesCarriedThroughAWallAreCounted) {
  const Scene s = small_silo(false);
  CoupledModel model(s, generate_packing(packing_request(s)));
  EXPECT_EQ(model.clamps().particles.pushed_inside, 0);  // nothing advected yet
  // Every node moving at 10 d/tau toward the wall at x = 0 until a discrete
  // step is due (the constraints hold the wall nodes): the particles next to
  // the wall would be carried through it.
  for (size_t n = 0; n < model.continuum().grid().nodes(); ++n) model.continuum().state().velocity[3 * n] = -10.0;
  while (model.discrete_steps() == 0) model.step();
  const ParticleClampTally& t = model.clamps().particles;
  std::printf("%ld advections stopped at a wall, largest correction %.3f d, total %.3f d\n", t.pushed_inside,
              t.largest_push, t.total_push);
  EXPECT_GT(t.pushed_inside, 0);
  EXPECT_GT(t.largest_push, 0.0);
  EXPECT_GE(t.total_push, t.largest_push);
}

TEST(Clamps, TheWallCorrectionsAreCountedWithTheSameBitsOnAPool) {
  // Issue 11: the advection runs on the worker pool by blocks of particles;
  // the corrections are counted in particle order, so the tally (a sum of
  // ~380 corrections in 4 discrete steps) and the particles have the same bits for any
  // thread count.
  const Scene s = small_silo(false);
  const Particles packing = generate_packing(packing_request(s));
  const auto carried_to_the_wall = [&](int threads) {
    CoupledModel model(s, packing);
    model.set_threads(threads);
    for (size_t n = 0; n < model.continuum().grid().nodes(); ++n) model.continuum().state().velocity[3 * n] = -10.0;
    while (model.discrete_steps() < 4) model.step();
    return std::make_pair(model.clamps().particles, model.particles());
  };
  const auto [serial, serial_particles] = carried_to_the_wall(1);
  ASSERT_GT(serial.pushed_inside, 200);
  for (int threads : {2, 3}) {
    const auto [pooled, pooled_particles] = carried_to_the_wall(threads);
    std::printf("%d threads: %ld corrections, total %.17g d (1 thread: %ld, %.17g d)\n", threads, pooled.pushed_inside,
                pooled.total_push, serial.pushed_inside, serial.total_push);
    EXPECT_EQ(pooled.pushed_inside, serial.pushed_inside);
    EXPECT_EQ(std::memcmp(&pooled.total_push, &serial.total_push, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&pooled.largest_push, &serial.largest_push, sizeof(double)), 0);
    EXPECT_TRUE(pooled_particles.x == serial_particles.x && pooled_particles.y == serial_particles.y &&
                pooled_particles.z == serial_particles.z);
  }
}

TEST(Clamps, OrdinaryDrainageStaysWithinTheStatedBounds) {
  const Scene s = small_silo(true);
  CoupledModel model(s, generate_packing(packing_request(s)));
  model.relax_to_equilibrium();
  const double initial = solid_volume(model.continuum());
  model.advance_to(6.0);
  const ClampTally t = model.clamps();
  std::printf("6 tau, %ld discrete steps: phi capped %.3g d^3 by the transport, %.3g by the feedback (most at once "
              "%.3g, %.2g of the solid %.1f d^3; %ld cells), floored %.3g, stranded %.3g; particles stopped at a wall "
              "%ld times, largest %.3g d, total %.3g d\n",
              model.discrete_steps(), t.phi.capped, t.phi.feedback_capped, t.phi.feedback_capped_largest,
              t.phi.feedback_capped_largest / initial, initial, t.phi.capped_cells, t.phi.floored, t.phi.stranded,
              t.particles.pushed_inside, t.particles.largest_push, t.particles.total_push);
  // Nothing reaches the top row.
  EXPECT_EQ(t.phi.capped, 0.0);
  // The feedback's surface row (clamp_tally.hh): measured 2.3 % of the solid
  // at once (16.3 d^3 in the first discrete steps, before the level set has
  // been nudged onto the pile; 104 d^3 over 45 steps), bounded at 5 %.
  EXPECT_LT(t.phi.feedback_capped_largest, 0.05 * initial);
  // The transport's floor and the surface's stranding, summed over the run: below 1 %.
  EXPECT_LT(t.phi.floored, 0.01 * initial);
  EXPECT_LT(t.phi.stranded, 0.01 * initial);
  // Particles stopped at a wall move less than a radius: the centre never
  // crosses into the wall by more than the sphere's own size. The largest are
  // at the slot's lip, over the closed base within a radius of the edge,
  // where the cell-wide interpolation of the outflow carries them down (0.20 d
  // with discrete steps every 0.05 d of strain-made overlap, 0.44 d with the
  // default 0.2 d: the push grows with the interval, their sum falls, 47 ->
  // 28 d).
  EXPECT_LT(t.particles.largest_push, 0.5);
}

}  // namespace
}  // namespace granflow
