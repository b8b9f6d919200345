#include "io/scene_keys.hh"

#include <cmath>
#include <type_traits>

#include <fmt/format.h>

namespace granflow {

namespace {

constexpr double kMaxPhi = 0.74;  // densest packing of equal spheres, rounded

constexpr Bound above(double v) { return {v, false}; }
constexpr Bound at_least(double v) { return {v, true}; }
constexpr Bound at_most(double v) { return {v, true}; }

/// A key whose kind follows from the type of `field` (the member it addresses).
template <class T>
SceneKey key(std::string_view section, std::string_view name, std::string_view unit, std::string_view help,
             T* (*field)(Scene&), std::optional<Bound> lo = std::nullopt, std::optional<Bound> hi = std::nullopt) {
  SceneKey k;
  k.section = section;
  k.name = name;
  k.unit = unit;
  k.help = help;
  k.lo = lo;
  k.hi = hi;
  if constexpr (std::is_same_v<T, double>) k.kind = KeyKind::Real, k.real = field;
  else if constexpr (std::is_same_v<T, int>) k.kind = KeyKind::Integer, k.integer = field;
  else if constexpr (std::is_same_v<T, bool>) k.kind = KeyKind::Boolean, k.boolean = field;
  else if constexpr (std::is_same_v<T, std::string>) k.kind = KeyKind::String, k.text = field;
  else if constexpr (std::is_same_v<T, PhiProfile>) k.kind = KeyKind::Profile, k.profile = field;
  else static_assert(sizeof(T) == 0, "no key kind for this member type");
  return k;
}

std::vector<SceneKey> make_keys() {
  return {
      // [scene]
      key("scene", "name", "",
          "name of the scene, shown in logs and the run summary; not empty",
          +[](Scene& s) { return &s.name; }),
      // [container]
      key("container", "width", "d",
          "x extent, wall to wall",
          +[](Scene& s) { return &s.container.width; }, above(0)),
      key("container", "depth", "d",
          "y extent (periodic)",
          +[](Scene& s) { return &s.container.depth; }, above(0)),
      key("container", "height", "d",
          "z extent of the grid above the base",
          +[](Scene& s) { return &s.container.height; }, above(0)),
      // [grid]
      key("grid", "h", "d",
          "grid spacing in x and z (adjusted so width / h is whole); <= min(width, height)",
          +[](Scene& s) { return &s.grid.h; }, above(0)),
      key("grid", "y_layers", "",
          "cell layers in y: 0 = automatic (1 for a quasi-2D scene), n > 0 forces n",
          +[](Scene& s) { return &s.grid.y_layers; }, at_least(0)),
      // [material]
      key("material", "fill_height", "d",
          "initial free-surface height; <= container.height",
          +[](Scene& s) { return &s.material.fill_height; }, above(0)),
      key("material", "phi", "",
          "uniform initial packing fraction (used when phi_profile is empty)",
          +[](Scene& s) { return &s.material.phi; }, above(0), at_most(kMaxPhi)),
      key("material", "phi_profile", "[d, 1]",
          "optional piecewise-linear [z, phi] pairs, z >= 0 increasing; overrides phi",
          +[](Scene& s) { return &s.material.phi_profile; }, above(0), at_most(kMaxPhi)),
      key("material", "bulk_modulus", "m g/d^2",
          "bulk modulus K",
          +[](Scene& s) { return &s.material.bulk_modulus; }, above(0)),
      key("material", "shear_modulus", "m g/d^2",
          "shear modulus G",
          +[](Scene& s) { return &s.material.shear_modulus; }, above(0)),
      key("material", "rheology", "",
          "plastic flow: \"local\" (Drucker-Prager return onto mu_y(phi)) or \"nonlocal\" (granular fluidity, "
          "mu_s = mu_y(phi), [nonlocal])",
          +[](Scene& s) { return &s.material.rheology; }),
      // [yield]
      key("yield", "mu_0", "",
          "yield friction coefficient at phi_0",
          +[](Scene& s) { return &s.yield.mu_0; }, at_least(0)),
      key("yield", "beta", "",
          "d mu_y / d phi",
          +[](Scene& s) { return &s.yield.beta; }),
      key("yield", "phi_0", "",
          "reference packing fraction of mu_y",
          +[](Scene& s) { return &s.yield.phi_0; }, above(0), at_most(kMaxPhi)),
      key("yield", "mu_min", "",
          "lower clamp of mu_y; <= mu_max",
          +[](Scene& s) { return &s.yield.mu_min; }, at_least(0)),
      key("yield", "mu_max", "",
          "upper clamp of mu_y",
          +[](Scene& s) { return &s.yield.mu_max; }, at_least(0)),
      key("yield", "phi_sep", "",
          "below this packing fraction the material is disconnected and carries no stress",
          +[](Scene& s) { return &s.yield.phi_sep; }, at_least(0), at_most(kMaxPhi)),
      key("yield", "rate_dependent", "",
          "enable mu(I): mu = mu_y + (mu_2 - mu_y) / (I_0 / I + 1)",
          +[](Scene& s) { return &s.yield.rate_dependent; }),
      key("yield", "mu_2", "",
          "mu(I) limit at large inertial number",
          +[](Scene& s) { return &s.yield.mu_2; }, at_least(0)),
      key("yield", "inertial_i0", "",
          "I_0 of mu(I)",
          +[](Scene& s) { return &s.yield.inertial_i0; }, above(0)),
      // [nonlocal]
      key("nonlocal", "a", "",
          "A: cooperativity length xi = A d / sqrt(|mu - mu_s|)",
          +[](Scene& s) { return &s.nonlocal.a; }, above(0)),
      key("nonlocal", "b", "",
          "b: local fluidity g_loc = sqrt(p / (rho_s d^2)) (mu - mu_s) / (b mu)",
          +[](Scene& s) { return &s.nonlocal.b; }, above(0)),
      key("nonlocal", "xi_max", "d",
          "cap of the cooperativity length xi (it diverges at mu = mu_s)",
          +[](Scene& s) { return &s.nonlocal.xi_max; }, above(0)),
      key("nonlocal", "delta_mu", "",
          "mu_2 - mu_s of a saturating local law mu = mu_s + delta_mu / (I_0 / I + 1), I_0 = delta_mu / b (0: linear)",
          +[](Scene& s) { return &s.nonlocal.delta_mu; }, at_least(0)),
      key("nonlocal", "tolerance", "",
          "relative residual at which the fluidity solve stops",
          +[](Scene& s) { return &s.nonlocal.tolerance; }, above(0), at_most(0.1)),
      key("nonlocal", "max_iterations", "",
          "conjugate-gradient iterations of the fluidity solve per step at most",
          +[](Scene& s) { return &s.nonlocal.max_iterations; }, at_least(1)),
      // [dilatancy]
      key("dilatancy", "enabled", "",
          "plastic volume change: rate beta gamma_dot_p, beta = k (phi - phi_eq(I)), phi_eq = phi_c - a_phi I",
          +[](Scene& s) { return &s.dilatancy.enabled; }),
      key("dilatancy", "k", "",
          "K_dil: dilatancy beta = K_dil (phi - phi_eq); expansion when denser than phi_eq",
          +[](Scene& s) { return &s.dilatancy.k; }, at_least(0)),
      key("dilatancy", "phi_c", "",
          "critical packing fraction: phi_eq at I -> 0 (critical friction mu_y(phi_c))",
          +[](Scene& s) { return &s.dilatancy.phi_c; }, above(0), at_most(kMaxPhi)),
      key("dilatancy", "a_phi", "",
          "phi_eq = phi_c - a_phi I, I = gamma_dot_p d / sqrt(p / rho_s)",
          +[](Scene& s) { return &s.dilatancy.a_phi; }, at_least(0)),
      // [orifice]
      key("orifice", "center", "d",
          "x of the slot centre; the slot must lie inside the base [0, container.width]",
          +[](Scene& s) { return &s.orifice.center; }),
      key("orifice", "width", "d",
          "slot width (not rounded to the grid)",
          +[](Scene& s) { return &s.orifice.width; }, above(0)),
      key("orifice", "open", "",
          "slot open at t = 0",
          +[](Scene& s) { return &s.orifice.open; }),
      key("orifice", "beverloo_k", "d",
          "Beverloo's k: the free-fall arch that caps the outflow spans width - k d",
          +[](Scene& s) { return &s.orifice.beverloo_k; }, at_least(0)),
      key("orifice", "exit_cap", "",
          "cap the downward speed over the slot by the free fall from that arch (false: the stress-free exit alone)",
          +[](Scene& s) { return &s.orifice.exit_cap; }),
      // [push]
      key("push", "x_min", "d",
          "left end of the pushed base section; <= x_max",
          +[](Scene& s) { return &s.push.x_min; }, at_least(0)),
      key("push", "x_max", "d",
          "right end of the pushed section; <= container.width (x_min == x_max: no plate)",
          +[](Scene& s) { return &s.push.x_max; }, at_least(0)),
      key("push", "speed", "d/tau",
          "plate speed at t = 0, positive up",
          +[](Scene& s) { return &s.push.speed; }),
      key("push", "z_max", "d",
          "highest plate position; < container.height",
          +[](Scene& s) { return &s.push.z_max; }, at_least(0)),
      // [walls]
      key("walls", "mu", "",
          "Coulomb friction coefficient of the side walls",
          +[](Scene& s) { return &s.walls.mu; }, at_least(0)),
      key("walls", "base_mu", "",
          "Coulomb friction coefficient of the base and the plate",
          +[](Scene& s) { return &s.walls.base_mu; }, at_least(0)),
      // [numerics]
      key("numerics", "cfl", "",
          "safety factor: dt = cfl * h / (c_p + |u|max)",
          +[](Scene& s) { return &s.numerics.cfl; }, above(0), at_most(1)),
      key("numerics", "dt", "tau",
          "forced time step (0: from the CFL limits)",
          +[](Scene& s) { return &s.numerics.dt; }, at_least(0)),
      key("numerics", "check_dt_limit", "",
          "refuse a forced dt above the predicted stability limit (off: find it from the solution)",
          +[](Scene& s) { return &s.numerics.check_dt_limit; }),
      key("numerics", "reinit_every", "steps",
          "level-set fast-marching reinitialisation interval",
          +[](Scene& s) { return &s.numerics.reinit_every; }, at_least(1)),
      key("numerics", "hourglass", "",
          "hourglass damping fraction per step",
          +[](Scene& s) { return &s.numerics.hourglass; }, at_least(0), at_most(0.5)),
      key("numerics", "relax_tolerance", "",
          "initial equilibrium: bulk |div sigma + rho g| / (rho g) to reach",
          +[](Scene& s) { return &s.numerics.relax_tolerance; }, above(0)),
      key("numerics", "relax_max_steps", "steps",
          "give up on the initial equilibrium after this many steps",
          +[](Scene& s) { return &s.numerics.relax_max_steps; }, at_least(1)),
      key("numerics", "max_speed_factor", "",
          "a speed above this times c_p is reported as an instability",
          +[](Scene& s) { return &s.numerics.max_speed_factor; }, above(0)),
      key("numerics", "elastic_damping", "",
          "damping of elastic vibration: fraction of critical damping of the grid's fastest mode",
          +[](Scene& s) { return &s.numerics.elastic_damping; }, at_least(0), at_most(0.9)),
      // [packing]
      key("packing", "source", "",
          "where the initial particles come from: \"generate\", or a packing file (LAMMPS dump or "
          "x y z diameter text; relative to the scene file's directory)",
          +[](Scene& s) { return &s.packing.source; }),
      key("packing", "seed", "",
          "seed of the packing generator: same seed, same packing",
          +[](Scene& s) { return &s.packing.seed; }, at_least(0)),
      key("packing", "diameter_min", "d",
          "generated diameters are uniform in [diameter_min, diameter_max]",
          +[](Scene& s) { return &s.packing.diameter_min; }, above(0)),
      key("packing", "diameter_max", "d",
          "largest generated diameter; >= diameter_min (equal: monodisperse)",
          +[](Scene& s) { return &s.packing.diameter_max; }, above(0)),
      key("packing", "friction", "",
          "Coulomb friction of the optional settling under gravity",
          +[](Scene& s) { return &s.packing.friction; }, at_least(0)),
      key("packing", "settle_time", "tau",
          "optional settling under gravity after the growth (0: none)",
          +[](Scene& s) { return &s.packing.settle_time; }, at_least(0)),
      key("packing", "cache", "",
          "reuse a generated packing from the packing cache ($GRANFLOW_CACHE or ~/.cache/granflow)",
          +[](Scene& s) { return &s.packing.cache; }),
      // [discrete]
      key("discrete", "enabled", "",
          "run the particles (coupled model); false: the continuum alone with phi from [material]",
          +[](Scene& s) { return &s.discrete.enabled; }),
      key("discrete", "max_strain_overlap", "d",
          "adaptive interval: a discrete step once the overlap the accumulated deformation can create in a "
          "material cell (|sym grad D| d) reaches this (0: not used)",
          +[](Scene& s) { return &s.discrete.max_strain_overlap; }, at_least(0), at_most(1.0)),
      key("discrete", "max_displacement", "d",
          "adaptive interval: a discrete step at the latest once the largest accumulated node displacement reaches this",
          +[](Scene& s) { return &s.discrete.max_displacement; }, above(0), at_most(2.0)),
      key("discrete", "fixed_interval", "steps",
          "a discrete step every this many continuum steps instead (0: adaptive; the seed used 250)",
          +[](Scene& s) { return &s.discrete.fixed_interval; }, at_least(0)),
      key("discrete", "max_interval", "tau",
          "longest interval between discrete steps, even at rest",
          +[](Scene& s) { return &s.discrete.max_interval; }, above(0)),
      key("discrete", "relaxation", "",
          "a: fraction of each overlap removed per relaxation sweep (spot model 0.8)",
          +[](Scene& s) { return &s.discrete.relaxation; }, above(0), at_most(1)),
      key("discrete", "sweeps", "",
          "overlap relaxation sweeps per discrete step",
          +[](Scene& s) { return &s.discrete.sweeps; }, at_least(0)),
      key("discrete", "skip_rest", "",
          "relax only particles in strained cells (and one cell around them); of the rest, do not advect those at rest",
          +[](Scene& s) { return &s.discrete.skip_rest; }),
      key("discrete", "relax_strain_overlap", "d",
          "with skip_rest: a cell's particles are relaxed once its strain since they were last relaxed, times d, exceeds this",
          +[](Scene& s) { return &s.discrete.relax_strain_overlap; }, at_least(0), at_most(1.0)),
      key("discrete", "rest_speed", "d/tau",
          "mean speed over the interval below which a particle is at rest",
          +[](Scene& s) { return &s.discrete.rest_speed; }, at_least(0)),
      key("discrete", "recycle", "",
          "put discharged particles back on the free surface (a run without end)",
          +[](Scene& s) { return &s.discrete.recycle; }),
      key("discrete", "recycle_seed", "",
          "PRNG seed of the recycling positions",
          +[](Scene& s) { return &s.discrete.recycle_seed; }, at_least(0)),
      key("discrete", "surface_nudge", "",
          "weight (0..1) of the level-set nudge toward the pile surface per discrete step",
          +[](Scene& s) { return &s.discrete.surface_nudge; }, at_least(0), at_most(1)),
      key("discrete", "phi_smoothing", "d",
          "standard deviation of the coarse graining of the deposited phi along x (0: none)",
          +[](Scene& s) { return &s.discrete.phi_smoothing; }, at_least(0), at_most(20)),
      // [physics]
      key("physics", "gravity", "d/tau^2",
          "gravity along -z",
          +[](Scene& s) { return &s.physics.gravity; }, at_least(0)),
  };
}

std::string bound_text(double v) { return fmt::format("{}", v); }

}  // namespace

std::string_view kind_name(KeyKind kind) {
  switch (kind) {
    case KeyKind::Real: return "a number";
    case KeyKind::Integer: return "an integer";
    case KeyKind::Boolean: return "a boolean (true or false)";
    case KeyKind::String: return "a string";
    case KeyKind::Profile: return "an array of [z, phi] pairs";
  }
  return "?";
}

std::string SceneKey::full_name() const { return fmt::format("{}.{}", section, name); }

std::string SceneKey::range_text() const {
  if (lo && hi)
    return fmt::format("in {}{}, {}{}", lo->inclusive ? '[' : '(', bound_text(lo->value),
                       bound_text(hi->value), hi->inclusive ? ']' : ')');
  if (lo) return fmt::format("{} {}", lo->inclusive ? ">=" : ">", bound_text(lo->value));
  if (hi) return fmt::format("{} {}", hi->inclusive ? "<=" : "<", bound_text(hi->value));
  return "";
}

bool SceneKey::in_range(double v) const {
  if (std::isnan(v)) return !lo && !hi;
  if (lo && (lo->inclusive ? v < lo->value : v <= lo->value)) return false;
  if (hi && (hi->inclusive ? v > hi->value : v >= hi->value)) return false;
  return true;
}

const std::vector<SceneKey>& scene_keys() {
  static const std::vector<SceneKey> keys = make_keys();
  return keys;
}

const std::vector<std::string_view>& scene_sections() {
  static const std::vector<std::string_view> sections = [] {
    std::vector<std::string_view> out;
    for (const auto& k : scene_keys())
      if (out.empty() || out.back() != k.section) out.push_back(k.section);
    return out;
  }();
  return sections;
}

const SceneKey* find_scene_key(std::string_view section, std::string_view name) {
  for (const auto& k : scene_keys())
    if (k.section == section && k.name == name) return &k;
  return nullptr;
}

}  // namespace granflow
