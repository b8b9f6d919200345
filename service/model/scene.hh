// Scene: every parameter of one simulated container, in DEM units
// (d = particle diameter, m = particle mass, g = gravity, tau = sqrt(d/g)).
// Filled from a TOML scene file by service/io/scene_file; the model only reads it.
// Positions: x across the silo (0..width), y the periodic depth (0..depth),
// z up (0 = base .. height).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "model/discrete/discrete_params.hh"

namespace granflow {

/// Solid density of a particle, m / d^3 (a sphere of diameter 1 has mass 1).
constexpr double kSolidDensity = 6.0 / 3.14159265358979323846;

struct ContainerParams {
  double width = 150.0;   ///< x extent, d
  double depth = 8.0;     ///< y extent (periodic), d
  double height = 70.0;   ///< z extent of the grid, d
};

struct GridParams {
  double h = 2.5;  ///< grid spacing in x and z, d (adjusted so width / h is whole)
  /// Cell layers in y: 0 = automatic (1 for a quasi-2D scene, i.e. nothing depends
  /// on y, which holds for every scene granflow describes today), n > 0 forces n
  /// layers of spacing depth / n (a 3D run of the same scene).
  int y_layers = 0;
};

/// Initial material: a pile filled to fill_height with packing fraction phi(z).
struct MaterialParams {
  double fill_height = 60.0;  ///< initial free-surface height, d
  double phi = 0.6;           ///< uniform initial packing fraction (used when phi_profile is empty)
  /// Optional piecewise-linear profile of (z in d, phi), sorted by z; overrides phi.
  std::vector<std::pair<double, double>> phi_profile;
  double bulk_modulus = 2000.0;   ///< K, m g / d^2
  double shear_modulus = 2000.0;  ///< G, m g / d^2
  /// Plastic flow: "local" (Drucker-Prager radial return onto mu_y(phi), [yield])
  /// or "nonlocal" (granular fluidity with mu_s = mu_y(phi), [nonlocal]); the
  /// default nonlocal measures better against the DEM (docs/calibration.md).
  std::string rheology = "nonlocal";
};

/// Drucker-Prager yield mu_y(phi) = clamp(mu_0 + beta (phi - phi_0), mu_min, mu_max),
/// with an optional mu(I) rate dependence. mu_0, beta, phi_0, phi_sep, the
/// moduli, the wall friction and beverloo_k are calibrated on the DEM
/// reference silo (docs/calibration.md).
struct YieldParams {
  double mu_0 = 0.40;     ///< friction coefficient at phi_0
  double beta = 4.0;      ///< d mu_y / d phi
  double phi_0 = 0.60;    ///< reference packing fraction
  double mu_min = 0.05;   ///< lower clamp of mu_y
  double mu_max = 1.0;    ///< upper clamp of mu_y
  double phi_sep = 0.45;  ///< below it the material is disconnected: no stress (the loose top layer of a DEM pile reads 0.47)
  bool rate_dependent = false;  ///< enable mu(I): mu = mu_y + (mu_2 - mu_y) / (I_0 / I + 1)
  double mu_2 = 0.9;            ///< mu(I) limit at large inertial number
  double inertial_i0 = 0.3;     ///< I_0 of mu(I)
};

/// Nonlocal granular fluidity (Kamrin & Koval 2012, Henann & Kamrin 2013;
/// model/continuum/fluidity.hh), used with material.rheology = "nonlocal".
/// The static friction mu_s is the yield law's mu_y(phi) ([yield]), so it keeps
/// the packing dependence the particles feed back.
struct NonlocalParams {
  double a = 0.48;             ///< A: xi = A d / sqrt(|mu - mu_s|)
  double b = 0.9377;           ///< b: g_loc = sqrt(p / (rho_s d^2)) (mu - mu_s) / (b mu)
  double xi_max = 10.0;        ///< cap of the cooperativity length xi, d
  /// Delta mu = mu_2 - mu_s of a saturating local law (Jop, Forterre &
  /// Pouliquen 2006: mu(I) = mu_s + Delta mu / (I_0 / I + 1), I_0 = Delta mu / b;
  /// their glass beads' 0.26 with I_0 0.279, whose ratio 0.93 is the papers' b):
  /// steady local flow never needs friction above mu_2. It makes the coupled
  /// discharge converge in h (docs/calibration.md, "A friction that
  /// saturates"). 0: the papers' linear law mu = mu_s + b I, unbounded.
  double delta_mu = 0.26;
  /// Relative residual of the fluidity solve. 1e-3 (issue 11, from 1e-6): the
  /// solve is warm-started from the last step's g, and the DEM guard's rows
  /// move by at most 0.0004 (6 d discharge -0.3 points), at h = 2.5 and 1.25,
  /// for 18 % less continuum time.
  double tolerance = 1e-3;
  int max_iterations = 200;    ///< conjugate-gradient iterations per step at most
};

/// Dilatancy (model/continuum/dilatancy.hh): sheared material changes volume
/// at beta gamma_dot_p, beta = k (phi - phi_eq(I)), phi_eq = phi_c - a_phi I,
/// toward the packing of steady flow at its inertial number; the critical
/// friction is mu_y(phi_c) ([yield]). Used with either rheology.
struct DilatancyParams {
  bool enabled = false;  ///< plastic volume change on (false: isochoric plastic flow); off by default (docs/calibration.md)
  double k = 4.0;        ///< K_dil: beta = K_dil (phi - phi_eq); 4 = yield.beta (Taylor: mu - mu_c = beta at I -> 0)
  double phi_c = 0.59;   ///< critical packing fraction, phi_eq at I -> 0 (fitted on the 6 d silo with orifice.beverloo_k 0.7)
  double a_phi = 0.2;    ///< phi_eq = phi_c - a_phi I (below b / yield.beta for steady mu(I) to rise with I)
};

/// Slot orifice in the base, across the whole depth.
struct OrificeParams {
  double center = 75.0;  ///< x of the slot centre, d
  double width = 8.0;    ///< slot width, d (not rounded to the grid)
  bool open = false;     ///< open at t = 0
  /// Beverloo's k: the free-fall arch over the slot spans width - beverloo_k d
  /// (particles cannot use the last ~d/2 at each edge), d.
  double beverloo_k = 1.2;
  /// Cap the downward speed over the slot by the free fall from that arch;
  /// false: no cap, the stress-free exit alone (issue 12: does Beverloo come out of the rheology?).
  bool exit_cap = true;
};

/// Rigid plate in the base section x_min..x_max, moving up at `speed`.
struct PushParams {
  double x_min = 0.0;   ///< d
  double x_max = 0.0;   ///< d (x_min == x_max: no plate)
  double speed = 0.0;   ///< d / tau, positive up
  double z_max = 20.0;  ///< highest plate position, d
};

struct WallParams {
  double mu = 0.7;        ///< Coulomb friction of the side walls
  double base_mu = 0.7;   ///< Coulomb friction of the base and the plate
};

struct NumericsParams {
  double cfl = 0.5;             ///< dt = cfl * h / (c_p + |u|max); 0 < cfl <= 1
  double dt = 0.0;              ///< forced time step, tau (0: from the CFL limits)
  /// Refuse a forced dt above the predicted stability limit
  /// (sqrt(1 + z^2) - z) h / c_p, z = elastic_damping. Off only to find the limit
  /// from the solution (plastic yield can cap an unstable mode and hide it).
  bool check_dt_limit = true;
  int reinit_every = 20;        ///< level-set fast-marching reinitialisation interval, steps
  double hourglass = 0.05;      ///< hourglass damping fraction per reference step 0.5 h / c_p (0..0.5)
  double relax_tolerance = 1e-4;  ///< initial equilibrium: |div sigma + rho g| / (rho g) in the bulk
  int relax_max_steps = 200000;   ///< give up on the initial equilibrium after this many steps
  double max_speed_factor = 1.0;  ///< |u| above this times c_p is reported as an instability
  /// Damping of elastic vibration: a viscous stress tau_v * (objective rate of
  /// the stress actually realised), tau_v = elastic_damping * h / c_p, i.e. this
  /// fraction of critical damping for the grid's fastest mode (0..0.9). Steady
  /// plastic flow (stress not changing) is not damped. Stable for
  /// dt < (sqrt(1 + z^2) - z) h / c_p.
  double elastic_damping = 0.3;
};

/// Where the initial particles come from, and how a generated packing is made
/// (model/packing/packing_generator.hh; a generated packing is cached by scene and seed).
struct PackingParams {
  /// "generate", or the path of a packing file (LAMMPS text dump or `x y z diameter`
  /// text); a relative path is relative to the scene file's directory.
  std::string source = "generate";
  int seed = 1;                ///< generator PRNG seed (>= 0): same seed, same packing
  double diameter_min = 0.9;   ///< generated diameters uniform in [min, max], d
  double diameter_max = 1.1;   ///< d (== diameter_min: monodisperse)
  double friction = 0.5;       ///< Coulomb friction of the optional settling under gravity
  double settle_time = 0.0;    ///< optional settling under gravity after growth, tau (0: none)
  bool cache = true;           ///< reuse a generated packing from the packing cache
};

struct PhysicsParams {
  double gravity = 1.0;  ///< g along -z, d / tau^2
};

struct Scene {
  std::string name = "scene";
  std::string source;  ///< file the scene came from (for messages)
  ContainerParams container;
  GridParams grid;
  MaterialParams material;
  YieldParams yield;
  NonlocalParams nonlocal;
  DilatancyParams dilatancy;
  OrificeParams orifice;
  PushParams push;
  WallParams walls;
  NumericsParams numerics;
  PackingParams packing;
  DiscreteParams discrete;
  PhysicsParams physics;
};

}  // namespace granflow
