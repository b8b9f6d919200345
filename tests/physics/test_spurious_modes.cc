// Verification 5: spurious modes of the Wilkins layout do not grow. On a
// relaxed static column we seed (a) the velocity hourglass u_x = u_z =
// eps (-1)^(i+k), which makes no strain at cell centres, and (b) the stress
// checkerboard sigma += eps' (-1)^(i+k) I, which makes no force at interior
// nodes, then run 1e5 steps and project the solution back onto each mode.
#include <gtest/gtest.h>

#include "scenes.hh"

namespace granflow {
namespace {

/// Amplitude of the node velocity hourglass (-1)^(i+k) (mean over free nodes).
double hourglass_amplitude(const ContinuumSolver& solver) {
  const Grid& g = solver.grid();
  double sum = 0;
  int count = 0;
  for (int k = 1; k < g.nz; ++k)
    for (int i = 1; i < g.nx; ++i) {
      const size_t n = g.node(i, 0, k);
      if (solver.state().node_mass[n] <= 0) continue;
      const double sign = (i + k) % 2 ? -1 : 1;
      sum += sign * 0.5 * (solver.node_velocity()[3 * n] + solver.node_velocity()[3 * n + 2]);
      ++count;
    }
  return std::abs(sum / count);
}

/// Amplitude of the pressure checkerboard (-1)^(i+k) over full cells.
double checkerboard_amplitude(const ContinuumSolver& solver) {
  const Grid& g = solver.grid();
  double sum = 0;
  int count = 0;
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const size_t c = g.cell(i, 0, k);
      if (solver.fill()[c] < 1) continue;
      const double sign = (i + k) % 2 ? -1 : 1;
      const double* s = &solver.stress()[6 * c];
      sum += sign * (s[0] + s[1] + s[2]) / 3;
      ++count;
    }
  return std::abs(sum / count);
}

TEST(SpuriousModes, HourglassAndCheckerboardDoNotGrow) {
  Scene s = test::column(20.0, 20.0, 2.5, 0.3);
  ContinuumSolver solver(s);
  solver.relax_to_equilibrium();
  const Grid& g = solver.grid();
  const double eps = 1e-3;
  for (int k = 0; k <= g.nz; ++k)
    for (int i = 1; i < g.nx; ++i)
      if (k > 0) {
        const size_t n = g.node(i, 0, k);
        if (solver.state().node_mass[n] <= 0) continue;
        const double sign = (i + k) % 2 ? -1 : 1;
        solver.state().velocity[3 * n] += sign * eps;
        solver.state().velocity[3 * n + 2] += sign * eps;
      }
  const double h0 = hourglass_amplitude(solver);
  const double c_before = checkerboard_amplitude(solver);
  for (int k = 0; k < g.nz; ++k)
    for (int i = 0; i < g.nx; ++i) {
      const size_t c = g.cell(i, 0, k);
      if (solver.fill()[c] < 1) continue;
      const double sign = (i + k) % 2 ? -1 : 1;
      for (int q = 0; q < 3; ++q) solver.state().stress[6 * c + q] -= sign * 0.5;
    }
  const double c0 = checkerboard_amplitude(solver);
  std::printf("seeded: hourglass %.3g, pressure checkerboard %.3g (before seeding %.3g)\n", h0, c0, c_before);
  double h_max = 0, c_max = 0;
  for (int n = 1; n <= 100000; ++n) {
    solver.step();
    if (n % 1000 == 0) {
      h_max = std::max(h_max, hourglass_amplitude(solver));
      c_max = std::max(c_max, checkerboard_amplitude(solver));
    }
  }
  std::printf("1e5 steps: hourglass now %.3g (max %.3g), checkerboard now %.3g (max %.3g), max speed %.3g\n",
              hourglass_amplitude(solver), h_max, checkerboard_amplitude(solver), c_max, test::max_speed(solver));
  EXPECT_LE(h_max, h0);
  EXPECT_LE(c_max, c0);
  EXPECT_LT(hourglass_amplitude(solver), 0.01 * h0);  // damped by the hourglass control
}

}  // namespace
}  // namespace granflow
