// Verification 9: the orifice. Under a settled pile, opening the slot makes
// material leave with a flux that grows with the width (6, 6.5 and 7 d all
// differ, in order: the width is not rounded to the 2.5 d grid), and closing
// it again brings the pile back to rest.
#include <gtest/gtest.h>

#include <string>

#include "scenes.hh"

namespace granflow {
namespace {

Scene pile(double width) {
  Scene s = test::column(40.0, 30.0, 2.5, 0.5);
  s.orifice.center = 20.0;
  s.orifice.width = width;
  return s;
}

/// Mass discharged in the 3 tau after opening.
double discharge(ContinuumSolver& solver) {
  solver.relax_to_equilibrium();
  solver.set_orifice_open(true);
  solver.advance_to(3.0);
  return solver.discharged_mass();
}

// The flux grows with the slot width even between grid points (6, 6.5, 7 d at
// h = 2.5): the partly open base faces count by their open fraction. With the
// exit-speed cap of the boundary (test_beverloo.cc) this checks the boundary's
// treatment of the slot edges, not a flow law.
TEST(Orifice, FluxGrowsWithWidth) {
  std::vector<double> out;
  for (double w : {6.0, 6.5, 7.0}) {
    ContinuumSolver solver(pile(w));
    out.push_back(discharge(solver));
    std::printf("width %.1f d: %.2f m discharged in 3 tau (%.2f m / tau)\n", w, out.back(), out.back() / 3);
  }
  EXPECT_GT(out[0], 1.0);
  EXPECT_GT(out[1], out[0] * 1.01);
  EXPECT_GT(out[2], out[1] * 1.01);
}

TEST(Orifice, MassInTheSiloPlusDischargedIsConserved) {
  ContinuumSolver solver(pile(6.0));
  const double initial = solver.total_mass();
  const double out = discharge(solver);
  const double balance = (solver.total_mass() + out) / initial - 1;
  std::printf("initial %.2f m, in the silo %.2f, discharged %.2f: balance error %+.3e\n", initial, solver.total_mass(),
              out, balance);
  EXPECT_GT(out, 0.0);
  // The level set is not conservative: the solid volume is moved conservatively,
  // but what the moving surface uncovers or covers between steps is not. With
  // the calibrated yield law (mu_0 0.40, beta 4: a deeper crater over the slot)
  // that error is 0.74 % over these 3 tau (0.38 % with mu_0 0.45, beta 2).
  EXPECT_LT(std::abs(balance), 0.01);
}

/// The closed pile's rest, per rheology: the decay 5 -> 20 tau after closing
/// must reach `decay` (local 0.18 measured; the nonlocal pile settles faster
/// at first, 0.077 against 0.083 after 5 tau, and then creeps at the same
/// 0.016 as the local one: 0.21 measured, bound 0.25).
void closing_brings_the_pile_to_rest(const char* rheology, double decay) {
  Scene s = pile(6.0);
  s.material.rheology = rheology;
  if (std::string(rheology) == "local") s.orifice.beverloo_k = 1.3;  // its calibrated k
  ContinuumSolver solver(s);
  const double leaving = discharge(solver);
  const double flowing = test::max_speed(solver);
  solver.set_orifice_open(false);
  solver.advance_to(8.0);
  const double after_5 = test::max_speed(solver);
  solver.advance_to(23.0);
  const double after_20 = test::max_speed(solver);
  const double extra = solver.discharged_mass() - leaving;
  std::printf("%s: open: max speed %.3g; closed: %.3g after 5 tau, %.3g after 20 tau; discharged after closing %.3g m\n",
              rheology, flowing, after_5, after_20, extra);
  EXPECT_GT(flowing, 0.5);
  // The open slot's speed is capped by the free-fall arch (2.05 at 6 d; 3.15
  // before the cap), the residual creep 20 tau after closing is not (0.021;
  // 0.024 before): bound it by 1.5 % of the flowing speed and a decay.
  EXPECT_LT(after_20, 0.015 * flowing);
  EXPECT_LT(after_20, decay * after_5) << rheology;
  EXPECT_EQ(extra, 0.0);
}

TEST(Orifice, ClosingBringsThePileToRest) {
  closing_brings_the_pile_to_rest("local", 0.2);
  closing_brings_the_pile_to_rest("nonlocal", 0.25);
}

}  // namespace
}  // namespace granflow
