// A long coupled run under a seeded random sequence of boundary commands, for
// the stability suite (issue 4, part 2): the default suite runs it for 5e4
// continuum steps (test_random_commands.cc), tests/stress for 1e6.
//
// Scene: a small silo (20 d wide, 4 d deep, 30 d tall, filled to 15 d, ~1300
// generated particles, h = 2.5 d: 8 x 12 cells) with a 4 d slot in the middle
// of the base and a plate under the left 6 d (z_max 8 d); discharged particles
// are recycled onto the free surface, so the run has no end. Every 0.2-3 tau
// (random) one command: the orifice toggled, or the plate speed stepped up,
// stepped down, reversed, set to zero, or jumped to a random value in
// [-1, 1] d/tau.
//
// Checked after every continuum step: every field finite, phi in [0, 0.74],
// kinetic energy at most M g H (the energy of the whole pile falling the
// container height: more would be made by the numerics); after every discrete
// step: every particle inside the container (x in [0, W], y in [0, depth),
// z in [0, H]) and not inside the plate (centre at or above its top over the
// plate section), the count balanced (with recycling the count stays the
// initial one, and each recycled particle took one new id: new ids =
// discharged), the discharge count never decreasing. The first violation
// stops the run and is reported.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>

#include "model/coupled_model.hh"
#include "model/errors.hh"
#include "model/packing/packing_generator.hh"

namespace granflow::test {

inline Scene random_boundary_scene() {
  Scene s;
  s.name = "random_boundary";
  s.container.width = 20.0;
  s.container.depth = 4.0;
  s.container.height = 30.0;
  s.material.fill_height = 15.0;
  s.orifice = {10.0, 4.0, false};
  s.push = {0.0, 6.0, 0.0, 8.0};
  s.discrete.recycle = true;
  return s;
}

/// What a run did and the extremes it reached.
struct RandomRunReport {
  std::string failure;          ///< first violated check (or the NumericalError), "" if none
  long steps = 0;               ///< continuum steps since t = 0
  double sim_time = 0;          ///< tau
  double wall_seconds = 0;      ///< the stepping, s (relaxation and packing excluded)
  long discrete_steps = 0;
  long commands = 0, orifice_toggles = 0, speed_changes = 0, jumps = 0;
  long discharged = 0;          ///< particles out through the slot (all recycled)
  size_t particles = 0;         ///< in the container at the end (= initial with recycling)
  double max_ke = 0;            ///< largest kinetic energy at any step, m g d
  double ke_bound = 0;          ///< M g H, m g d
  double phi_min = 1, phi_max = 0;  ///< over all cells holding material, all steps
  double max_speed = 0;         ///< largest node speed, sqrt(g d)
  double max_plate = 0;         ///< highest plate position, d
  double min_speed_cmd = 0, max_speed_cmd = 0;  ///< commanded plate speeds, d/tau
  double max_overlap = 0;       ///< largest overlap after a relaxation, d
  double solid = 0;             ///< the continuum's solid volume at t = 0, d^3
  ClampTally clamps;            ///< what the model's bounds changed over the run
};

inline std::string describe(const RandomRunReport& r) {
  std::ostringstream s;
  s << r.steps << " continuum steps (" << r.sim_time << " tau) in " << r.wall_seconds << " s ("
    << r.steps / std::max(r.wall_seconds, 1e-9) << " steps/s), " << r.discrete_steps << " discrete steps; "
    << r.commands << " commands (" << r.orifice_toggles << " orifice toggles, " << r.speed_changes
    << " speed changes of which " << r.jumps << " jumps; plate speed " << r.min_speed_cmd << " .. "
    << r.max_speed_cmd << " d/tau, plate up to " << r.max_plate << " d); " << r.discharged
    << " discharged and recycled, " << r.particles << " in the silo; max KE " << r.max_ke << " (bound M g H "
    << r.ke_bound << ", ratio " << r.max_ke / r.ke_bound << "), max speed " << r.max_speed << ", phi "
    << r.phi_min << " .. " << r.phi_max << ", max overlap " << r.max_overlap << "; clamps: phi capped "
    << r.clamps.phi.capped << " d^3 by the transport, " << r.clamps.phi.feedback_capped
    << " by the feedback (most at once " << r.clamps.phi.feedback_capped_largest << "), floored "
    << r.clamps.phi.floored << ", stranded " << r.clamps.phi.stranded << " (solid " << r.solid << " d^3); "
    << r.clamps.particles.pushed_inside << " particle advections stopped at a wall (largest "
    << r.clamps.particles.largest_push << " d)";
  return s.str();
}

/// Runs the scene for `steps` continuum steps under commands drawn from `seed`.
inline RandomRunReport random_boundary_run(long steps, std::uint64_t seed) {
  const Scene s = random_boundary_scene();
  CoupledModel model(s, generate_packing(packing_request(s)));
  model.relax_to_equilibrium();
  const size_t initial = model.particles().size();
  std::int64_t first_new_id = 0;
  double mass = 0;
  for (size_t n = 0; n < initial; ++n) {
    first_new_id = std::max(first_new_id, model.particles().id[n] + 1);
    mass += kSolidDensity * M_PI / 6 * std::pow(model.particles().diameter[n], 3);
  }
  RandomRunReport r;
  r.ke_bound = mass * s.physics.gravity * s.container.height;
  r.solid = model.continuum().total_mass() / kSolidDensity;
  std::uint64_t state = seed;
  auto uniform = [&] {  // splitmix64 in [0, 1)
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  bool open = false;
  double speed = 0, next_command = 0;
  long last_discharged = 0, last_discrete = 0;
  auto fail = [&](const std::string& what) {
    if (!r.failure.empty()) return;  // the first violation is the one reported
    std::ostringstream m;
    m << "step " << model.continuum().steps() << ", t = " << model.time() << ": " << what;
    r.failure = m.str();
  };
  const auto start = std::chrono::steady_clock::now();
  try {
    while (model.continuum().steps() < steps && r.failure.empty()) {
      if (model.time() >= next_command) {
        next_command = model.time() + 0.2 + 2.8 * uniform();
        ++r.commands;
        const double pick = uniform();
        if (pick < 0.3) {
          open = !open;
          model.set_orifice_open(open);
          ++r.orifice_toggles;
        } else {
          if (pick < 0.45) speed += 0.05 + 0.15 * uniform();        // step up
          else if (pick < 0.6) speed -= 0.05 + 0.15 * uniform();    // step down
          else if (pick < 0.72) speed = -speed;                     // reversed
          else if (pick < 0.84) speed = 0;                          // stopped
          else speed = 2 * uniform() - 1, ++r.jumps;                // abrupt jump
          speed = std::clamp(speed, -1.0, 1.0);
          model.set_push_speed(speed);
          ++r.speed_changes;
          r.min_speed_cmd = std::min(r.min_speed_cmd, speed), r.max_speed_cmd = std::max(r.max_speed_cmd, speed);
        }
      }
      model.step();
      const ContinuumSolver& c = model.continuum();
      const auto& u = c.node_velocity();
      const auto& m = c.state().node_mass;
      double ke = 0;
      for (size_t n = 0; n < m.size(); ++n) {
        const double u2 = u[3 * n] * u[3 * n] + u[3 * n + 1] * u[3 * n + 1] + u[3 * n + 2] * u[3 * n + 2];
        if (!std::isfinite(u2)) {
          fail("non-finite velocity");
          break;
        }
        ke += 0.5 * m[n] * u2;
        if (m[n] > 0) r.max_speed = std::max(r.max_speed, std::sqrt(u2));
      }
      r.max_ke = std::max(r.max_ke, ke);
      if (!(ke <= r.ke_bound)) fail("kinetic energy " + std::to_string(ke) + " above M g H");
      for (double v : c.stress())
        if (!std::isfinite(v)) fail("non-finite stress");
      for (size_t cell = 0; cell < c.phi().size(); ++cell) {
        const double p = c.phi()[cell];
        if (!(p >= 0.0 && p <= 0.74)) fail("phi " + std::to_string(p) + " outside [0, 0.74]");
        if (c.fill()[cell] > 0) r.phi_min = std::min(r.phi_min, p), r.phi_max = std::max(r.phi_max, p);
      }
      r.max_plate = std::max(r.max_plate, c.plate_height());
      if (model.discrete_steps() == last_discrete) continue;
      last_discrete = model.discrete_steps();
      r.max_overlap = std::max(r.max_overlap, model.max_overlap());
      const Particles& p = model.particles();
      if (p.size() != initial) fail("particle count " + std::to_string(p.size()) + " != initial " + std::to_string(initial));
      if (model.discharged() < last_discharged) fail("discharge count decreased");
      last_discharged = model.discharged();
      std::int64_t max_id = first_new_id - 1;
      for (size_t n = 0; n < p.size(); ++n) {
        max_id = std::max(max_id, p.id[n]);
        const bool inside = p.x[n] >= 0 && p.x[n] <= s.container.width && p.y[n] >= 0 &&
                            p.y[n] < s.container.depth && p.z[n] >= 0 && p.z[n] <= s.container.height;
        const bool over_plate = p.x[n] >= s.push.x_min && p.x[n] <= s.push.x_max;
        if (!inside || (over_plate && p.z[n] < c.plate_height())) {
          std::ostringstream m;
          m << "particle " << p.id[n] << " at (" << p.x[n] << ", " << p.y[n] << ", " << p.z[n]
            << ") outside the container (plate at " << c.plate_height() << ")";
          fail(m.str());
          break;
        }
      }
      if (max_id + 1 - first_new_id != model.discharged())
        fail("new ids " + std::to_string(max_id + 1 - first_new_id) + " != discharged " +
             std::to_string(model.discharged()));
    }
  } catch (const NumericalError& e) {
    r.failure = e.what();
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.steps = model.continuum().steps();
  r.sim_time = model.time();
  r.discrete_steps = model.discrete_steps();
  r.discharged = model.discharged();
  r.particles = model.particles().size();
  r.clamps = model.clamps();
  return r;
}

}  // namespace granflow::test
