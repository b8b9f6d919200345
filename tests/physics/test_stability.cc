// Verification 7: the time-step limit. The layout's fastest mode is the
// two-cell x (or z) oscillation u = (-1)^i with omega_max = 2 c_p / h, and the
// symplectic (velocity, then stress) Euler step is stable for
// omega_max dt < 2, so the predicted limit is dt_crit = h / c_p (factor 1.0).
// The elastic damping (numerics.elastic_damping = z, the fraction of critical
// damping of that mode) lowers it to (sqrt(1 + z^2) - z) h / c_p: 0.744 for the
// default z = 0.3, which the default dt = 0.5 h / c_p stays below (measured
// here: 1.017 and 0.765). With the time step
// forced (numerics.dt), a bisection finds the largest stable step; 0.9 of it
// stays bounded for 1e5 steps, and 1.5 times it is detected from the solution
// (NumericalError naming the instability) before anything is non-finite.
#include <gtest/gtest.h>

#include "model/errors.hh"
#include "scenes.hh"

namespace granflow {
namespace {

/// A settled column of elastic material (mu_y = 2, never yields): plastic
/// yield lowers the tangent stiffness and so would raise the limit (we measured
/// 1.18 h/c_p with the default yield law), and it caps the stress of a growing
/// mode, which hides the instability instead of removing it.
Scene stability_column(double dt, double damping) {
  Scene s = test::column(20.0, 25.0, 2.5, 0.3);
  s.yield.mu_0 = s.yield.mu_min = s.yield.mu_max = 2.0;
  s.numerics.dt = dt;
  s.numerics.elastic_damping = damping;
  s.numerics.check_dt_limit = false;  // find the limit from the solution
  return s;
}

/// Relaxes with the safe default step, then runs `steps` at the forced dt.
/// Returns the error message, or "" if the run stayed stable.
std::string run_forced(double dt, double damping, long steps, double* final_speed = nullptr) {
  ContinuumSolver relaxed(stability_column(0.0, damping));
  relaxed.relax_to_equilibrium();
  ContinuumSolver solver(stability_column(dt, damping));
  solver.state() = relaxed.state();
  solver.state().dt = dt;
  // Seed every mode, the fastest included, with a small random-sign velocity.
  unsigned seed = 12345;
  for (double& u : solver.state().velocity) {
    seed = seed * 1103515245u + 12345u;
    u += 1e-6 * ((seed >> 16) % 2 ? 1 : -1);
  }
  try {
    for (long n = 0; n < steps; ++n) solver.step();
  } catch (const NumericalError& e) {
    return e.what();
  }
  if (final_speed) *final_speed = test::max_speed(solver);
  return "";
}

/// Largest stable forced step in units of h / c_p, by bisection. A step is
/// unstable when the seeded 1e-6 noise has grown a hundredfold within 3000
/// steps (or the solver reported it): near the limit growth is slow, so
/// waiting for the runaway alone would overestimate the limit.
double largest_stable_step(double damping, double h_over_c) {
  double stable = 0.3, unstable = 2.0;
  while (unstable - stable > 0.01) {
    const double mid = 0.5 * (stable + unstable);
    double speed = 0;
    const bool ok = run_forced(mid * h_over_c, damping, 3000, &speed).empty() && speed < 1e-4;
    (ok ? stable : unstable) = mid;
  }
  return stable;
}

TEST(Stability, LargestStableStepMatchesPrediction) {
  const double damping = NumericsParams{}.elastic_damping;
  ContinuumSolver reference(stability_column(0.0, damping));
  const double h_over_c = reference.grid().h / reference.wave_speed();
  for (double z : {0.0, damping}) {
    const double predicted = std::sqrt(1 + z * z) - z;
    const double measured = largest_stable_step(z, h_over_c);
    std::printf("elastic_damping %.2f: largest stable dt = %.3f h/c_p, predicted %.3f (h/c_p = %.5f tau)\n", z,
                measured, predicted, h_over_c);
    EXPECT_GT(measured, 0.9 * predicted);
    EXPECT_LT(measured, 1.2 * predicted);
  }
  const double stable = largest_stable_step(damping, h_over_c);

  double speed = 0;
  const std::string bounded = run_forced(0.9 * stable * h_over_c, damping, 100000, &speed);
  std::printf("0.9 x limit, 1e5 steps: %s, final max speed %.3g\n", bounded.empty() ? "bounded" : bounded.c_str(),
              speed);
  EXPECT_EQ(bounded, "");
  EXPECT_LT(speed, 1e-2);

  const std::string blown = run_forced(1.5 * stable * h_over_c, damping, 1000);
  std::printf("1.5 x limit: %s\n", blown.c_str());
  EXPECT_NE(blown.find("unstable"), std::string::npos) << blown;
}

TEST(Stability, ForcedStepAboveThePredictedLimitIsRefused) {
  // With the check on (the default), a forced step above the predicted limit
  // is refused at the first step, for any material: plastic yield would
  // otherwise cap the growing mode and hide it.
  Scene s = test::column(20.0, 25.0, 2.5, 0.3);
  ContinuumSolver probe(s);
  const double z = s.numerics.elastic_damping;
  const double limit = (std::sqrt(1 + z * z) - z) * probe.grid().h / probe.wave_speed();
  s.numerics.dt = 0.99 * limit;
  ContinuumSolver below(s);
  below.relax_to_equilibrium();
  EXPECT_NO_THROW(below.advance_to(2.0));
  s.numerics.dt = 1.01 * limit;
  ContinuumSolver above(s);
  above.relax_to_equilibrium();  // the relaxation takes the safe step
  try {
    above.step();
    FAIL() << "a step above the limit was taken";
  } catch (const NumericalError& e) {
    std::printf("%s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("stability limit"), std::string::npos);
    EXPECT_EQ(above.steps(), 0);
  }
}

}  // namespace
}  // namespace granflow
