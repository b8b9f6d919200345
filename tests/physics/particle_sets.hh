// Particle sets, containers and the brute-force reference sweep for the relaxation tests
// (test_overlap_relaxation, test_relaxation_reuse).
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "model/discrete/overlap_relaxation.hh"
#include "model/discrete/particles.hh"

namespace granflow::test {

/// A box: side walls at x = 0 and width, periodic depth, closed base, no slot or plate, d.
inline WallGeometry box(double width, double depth) {
  WallGeometry w;
  w.width = width;
  w.depth = depth;
  return w;
}

/// n spheres of diameter 0.9..1.1 at uniformly random centres in
/// [r, width - r] x [0, depth) x [r, height - r] (fixed seed): heavily overlapping.
inline Particles random_set(size_t n, double width, double depth, double height, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  Particles p;
  for (size_t i = 0; i < n; ++i) {
    const double d = 0.9 + 0.2 * u(rng), r = d / 2;
    p.add(r + (width - d) * u(rng), depth * u(rng), r + (height - d) * u(rng), d, std::int64_t(i));
  }
  return p;
}

/// The documented rule (overlap_relaxation.hh) pair by pair over all N^2 pairs,
/// in a box with side walls and a closed base: `sweeps` Jacobi sweeps.
inline void brute_force_sweeps(Particles& p, const std::vector<std::uint8_t>& active, double width, double depth, double a,
                        int sweeps) {
  const size_t n = p.size();
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    std::vector<double> ux(n, 0), uy(n, 0), uz(n, 0);
    for (size_t i = 0; i < n; ++i)
      for (size_t j = i + 1; j < n; ++j) {
        if (!active[i] && !active[j]) continue;
        const double dx = p.x[j] - p.x[i], dz = p.z[j] - p.z[i];
        double dy = p.y[j] - p.y[i];
        dy -= depth * std::round(dy / depth);
        const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
        const double z = 0.5 * (p.diameter[i] + p.diameter[j]) - dist;
        if (z <= 0) continue;
        const double share = (active[i] && active[j] ? 0.5 : 1.0) * a * z;
        if (active[i]) ux[i] -= share * dx / dist, uy[i] -= share * dy / dist, uz[i] -= share * dz / dist;
        if (active[j]) ux[j] += share * dx / dist, uy[j] += share * dy / dist, uz[j] += share * dz / dist;
      }
    for (size_t i = 0; i < n; ++i) {
      if (!active[i]) continue;
      const double r = 0.5 * p.diameter[i];
      if (p.x[i] < r) ux[i] += a * (r - p.x[i]);
      if (p.x[i] > width - r) ux[i] -= a * (p.x[i] - (width - r));
      if (p.z[i] < r) uz[i] += a * (r - p.z[i]);
      p.x[i] += ux[i], p.z[i] += uz[i];
      const double y = p.y[i] + uy[i];
      p.y[i] = y - depth * std::floor(y / depth);
    }
  }
}

}  // namespace granflow::test
