// Packing generator: fills a container (walls at x = 0 and x = width, periodic
// in y over depth, flat base at z = 0) to a fill height with a static random
// packing of spheres settled under gravity, as the start of a discrete run.
//
// Method (a growth algorithm, Lubachevsky-Stillinger-like without velocities):
// the spheres, shrunk to packing fraction 0.2, are placed at random without
// overlap in the fill volume; they are grown back to size in 40 stages, each
// followed by a few Gauss-Seidel overlap-relaxation sweeps (pairs pushed apart
// along their normal, the walls, the base and a lid half a diameter above the
// fill height push alone), then relaxed until the largest overlap is below
// 0.005 d. The solid volume placed (0.585 of the fill volume) sets the packing
// fraction: ~0.59-0.60 in the bulk, lower in the layered rows at the walls, as
// in the DEM pour. Optionally (settle_time > 0) a damped soft-sphere dynamics
// under gravity with Coulomb-limited viscous friction follows, before the last
// sweeps. Spheres whose centre lies above the fill height are removed (a flat
// top). The same request gives the bitwise same packing (own PRNG, no library
// distributions, one thread, a fixed order of operations).
#pragma once

#include <cstdint>

#include "model/discrete/particles.hh"
#include "model/scene.hh"

namespace granflow {

/// What to generate. Lengths in d (the mean particle diameter is about 1).
struct PackingRequest {
  double width = 40.0;        ///< container x extent, wall to wall, d
  double depth = 8.0;         ///< periodic y extent, d (>= 3 diameter_max)
  double fill_height = 40.0;  ///< no centre above this height, d
  double diameter_min = 0.9;  ///< smallest diameter, d (uniform in [min, max])
  double diameter_max = 1.1;  ///< largest diameter, d (== min: monodisperse)
  std::uint64_t seed = 1;     ///< PRNG seed: same seed, same packing
  double friction = 0.5;      ///< Coulomb coefficient of the optional settling contacts (>= 0)
  double settle_time = 0.0;   ///< optional settling under gravity, tau (0: none; stops earlier at rest)
};

/// Figures of one generation, for logs and tests.
struct PackingStats {
  int settle_steps = 0;      ///< dynamics steps run (fewer than settle_time / 0.004 tau: stopped at rest)
  double settle_max_speed = 0;  ///< largest particle speed when the settling stopped, sqrt(g d)
  int relax_sweeps = 0;      ///< overlap relaxation sweeps run
  size_t placed = 0;         ///< spheres placed before the top was cut
  double max_overlap = 0;    ///< largest pair or wall overlap at the end, d
};

/// The request a scene makes: its container, material.fill_height and [packing].
PackingRequest packing_request(const Scene& scene);

/// Generates the packing; ids are 0..n-1 in storage order. Throws ConfigError
/// for an impossible request (non-positive sizes, depth < 3 diameter_max, ...).
Particles generate_packing(const PackingRequest& request, PackingStats* stats = nullptr);

}  // namespace granflow
