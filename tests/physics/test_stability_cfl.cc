// Stability suite 1 (issue 4): the largest stable CFL safety factor
// (numerics.cfl, dt = cfl h / (c_p + max |u|)) of a small draining silo with
// the default material, yield law and damping, for the continuum alone and for
// the coupled model (particles on). The scene validation caps numerics.cfl at
// 1 and the solver refuses a factor above the predicted limit
// sqrt(1 + z^2) - z (0.744 for the default damping z = 0.3) unless
// numerics.check_dt_limit = false; the Scene is built in code here with the
// check off, so the sweep can go past both.
//
// A factor is stable when kRunTime of drainage through the open slot (from the
// static equilibrium relaxed at the default factor) ends without a NumericalError
// and its kinetic energy stays bounded: at no step above twice the largest of
// a reference run at a quarter of the default factor (the flow itself, which
// does not depend on the step once it has converged). A bisection between the
// default (which must be stable) and 3 finds the limit to 0.02; the default
// must sit at or below 90 % of it. Measured figures: docs/stability.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "model/coupled_model.hh"
#include "model/errors.hh"
#include "model/packing/packing_generator.hh"
#include "scenes.hh"

namespace granflow {
namespace {

constexpr double kRunTime = 10.0;  ///< tau of drainage per trial

/// silo_small (config/tests) 4 d deep (the packing generator needs 3 diameters):
/// 30 d wide, filled to 20 d, a 6 d slot open from t = 0, the scene defaults for
/// everything else (walls mu 0.5, K, G, yield, damping).
Scene small_silo(double cfl, bool particles) {
  Scene s;
  s.name = "cfl_sweep";
  s.container.width = 30.0;
  s.container.depth = 4.0;
  s.container.height = 25.0;
  s.material.fill_height = 20.0;
  s.orifice = {15.0, 6.0, true};
  s.discrete.enabled = particles;
  s.numerics.cfl = cfl;
  s.numerics.check_dt_limit = false;  // the sweep goes past the predicted limit
  return s;
}

/// Kinetic energy of the continuum, m g d (sum of 1/2 m |u|^2 over the nodes).
double kinetic_energy(const ContinuumSolver& c) {
  const auto& u = c.node_velocity();
  const auto& m = c.state().node_mass;
  double e = 0;
  for (size_t n = 0; n < m.size(); ++n)
    e += 0.5 * m[n] * (u[3 * n] * u[3 * n] + u[3 * n + 1] * u[3 * n + 1] + u[3 * n + 2] * u[3 * n + 2]);
  return e;
}

struct Trial {
  std::string error;   ///< the NumericalError's message, "" if none
  double max_ke = 0;   ///< largest kinetic energy at any step, m g d
  long steps = 0;      ///< continuum steps taken after t = 0
};

/// Drains the small silo at `cfl` for kRunTime from the static equilibrium
/// found at the default factor (the relaxation's pseudo-time steps have their
/// own, lower limit: docs/stability.md).
Trial run_trial(double cfl, bool particles) {
  const Scene s = small_silo(cfl, particles);
  const Scene safe = small_silo(NumericsParams{}.cfl, particles);
  Trial t;
  try {
    if (particles) {
      static const Particles packing = generate_packing(packing_request(s));
      static const ContinuumState relaxed = [&] {
        CoupledModel model(safe, packing);
        model.relax_to_equilibrium();
        return model.continuum().state();
      }();
      CoupledModel model(s, packing);
      model.continuum().state() = relaxed;
      while (model.time() < kRunTime - 1e-9) {
        model.step(kRunTime);
        t.max_ke = std::max(t.max_ke, kinetic_energy(model.continuum()));
      }
      t.steps = model.continuum().steps();
    } else {
      static const ContinuumState relaxed = [&] {
        ContinuumSolver solver(safe);
        solver.relax_to_equilibrium();
        return solver.state();
      }();
      ContinuumSolver solver(s);
      solver.state() = relaxed;
      while (solver.time() < kRunTime - 1e-9) {
        solver.step(kRunTime);
        t.max_ke = std::max(t.max_ke, kinetic_energy(solver));
      }
      t.steps = solver.steps();
    }
  } catch (const NumericalError& e) {
    t.error = e.what();
  }
  return t;
}

struct Limit {
  double stable = 0, unstable = 0;  ///< bracket of the limit
  std::string failure;              ///< why `unstable` failed
};

Limit largest_stable_cfl(bool particles) {
  const double default_cfl = NumericsParams{}.cfl;
  const Trial reference = run_trial(0.25 * default_cfl, particles);
  EXPECT_EQ(reference.error, "");
  const double bound = 2.0 * reference.max_ke;
  auto stable = [&](double cfl, std::string* why) {
    const Trial t = run_trial(cfl, particles);
    const bool ok = t.error.empty() && t.max_ke <= bound;
    std::printf("  cfl %.3f: %s, %ld steps, max KE %.4g (bound %.4g)\n", cfl,
                t.error.empty() ? "ran" : "NumericalError", t.steps, t.max_ke, bound);
    if (!ok && why) *why = t.error.empty() ? "kinetic energy above the bound" : t.error;
    return ok;
  };
  Limit l{default_cfl, 3.0, ""};
  EXPECT_TRUE(stable(default_cfl, nullptr)) << "the default factor is unstable";
  if (stable(l.unstable, nullptr)) {
    ADD_FAILURE() << "no instability found up to cfl " << l.unstable;
    return l;
  }
  while (l.unstable - l.stable > 0.02) {
    const double mid = 0.5 * (l.stable + l.unstable);
    std::string why;
    if (stable(mid, &why))
      l.stable = mid;
    else
      l.unstable = mid, l.failure = why;
  }
  return l;
}

TEST(StabilityCfl, ContinuumDefaultIsAtMostNinetyPercentOfTheLimit) {
  const Limit l = largest_stable_cfl(false);
  const double default_cfl = NumericsParams{}.cfl;
  std::printf("continuum alone: largest stable cfl %.3f (unstable at %.3f: %s); default %.2f = %.0f %% of it\n",
              l.stable, l.unstable, l.failure.substr(0, 160).c_str(), default_cfl, 100 * default_cfl / l.stable);
  EXPECT_LE(default_cfl, 0.9 * l.stable);
}

TEST(StabilityCfl, CoupledDefaultIsAtMostNinetyPercentOfTheLimit) {
  const Limit l = largest_stable_cfl(true);
  const double default_cfl = NumericsParams{}.cfl;
  std::printf("coupled model: largest stable cfl %.3f (unstable at %.3f: %s); default %.2f = %.0f %% of it\n",
              l.stable, l.unstable, l.failure.substr(0, 160).c_str(), default_cfl, 100 * default_cfl / l.stable);
  EXPECT_LE(default_cfl, 0.9 * l.stable);
}

TEST(StabilityCfl, FactorAboveThePredictedLimitIsRefused) {
  Scene s = small_silo(0.75, false);
  s.numerics.check_dt_limit = true;
  try {
    ContinuumSolver solver(s);
    FAIL() << "cfl 0.75 accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("stability limit 0.744"), std::string::npos) << e.what();
  }
  s.numerics.cfl = 0.74;
  EXPECT_NO_THROW(ContinuumSolver{s});
}

}  // namespace
}  // namespace granflow
