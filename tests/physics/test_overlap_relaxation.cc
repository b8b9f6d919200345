// Verification 2 of issue 3 (the spot model's overlap relaxation) and the
// cell list it runs on:
// - on a random overlapping set at phi <= 0.55 the packing badness (sum of
//   squared overlaps) falls every sweep and within 50 sweeps the largest
//   overlap is under 0.01 d: a jittered set at phi 0.55 and a uniformly random
//   one at phi 0.35; a uniformly random set at phi 0.55 only falls every sweep
//   (it needs ~400 sweeps, see its test);
// - one sweep moves an isolated pair, a particle at a wall, the base, the slot
//   edges and the plate by exactly the Jacobi displacement a z;
// - the cell list finds exactly the pairs an O(N^2) search finds, periodic y included.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <vector>

#include "model/discrete/cell_list.hh"
#include "model/discrete/overlap_relaxation.hh"
#include "particle_sets.hh"

namespace granflow {
namespace {

constexpr double kPi = 3.14159265358979323846;

using test::box;
using test::random_set;

// ---------------------------------------------------------------- cell list

using Pair = std::tuple<size_t, size_t, double>;  // i < j, overlap

std::vector<Pair> brute_force_pairs(const Particles& p, double depth) {
  std::vector<Pair> pairs;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j) {
      const double dx = p.x[j] - p.x[i], dz = p.z[j] - p.z[i];
      double dy = p.y[j] - p.y[i];
      dy -= depth * std::round(dy / depth);  // minimum image
      const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
      const double reach = 0.5 * (p.diameter[i] + p.diameter[j]);
      if (dist < reach) pairs.emplace_back(i, j, reach - dist);
    }
  return pairs;
}

class CellListDepth : public ::testing::TestWithParam<double> {};

TEST_P(CellListDepth, FindsExactlyTheBruteForcePairs) {
  const double width = 13.0, depth = GetParam(), height = 15.0;
  // Moderately dense so there are many pairs, and some centres on y = 0 and
  // near y = depth so periodic pairs are exercised.
  Particles p = random_set(size_t(0.5 * width * depth * height / (kPi / 6)), width, depth, height, 7);
  for (size_t i = 0; i < p.size(); i += 17) p.y[i] = (i % 2) ? 0.0 : depth - 1e-3;
  CellList cells(width, depth);
  cells.build(p);
  std::vector<Pair> found;
  cells.for_each_overlap([&](size_t i, size_t j, double dx, double dy, double dz, double dist, double ov) {
    EXPECT_NEAR(std::sqrt(dx * dx + dy * dy + dz * dz), dist, 1e-12);
    EXPECT_NEAR(p.x[j] - p.x[i], dx, 1e-12);
    found.emplace_back(std::min(i, j), std::max(i, j), ov);
  });
  std::vector<Pair> expected = brute_force_pairs(p, depth);
  std::sort(found.begin(), found.end());
  std::sort(expected.begin(), expected.end());
  const auto bins = cells.bins();
  long periodic = 0;
  for (const Pair& e : expected) periodic += std::abs(p.y[std::get<1>(e)] - p.y[std::get<0>(e)]) > depth / 2;
  std::printf("depth %.2f: %zu particles, bins %d x %d x %d, %zu pairs (%ld across the periodic seam)\n", depth,
              p.size(), bins[0], bins[1], bins[2], expected.size(), periodic);
  ASSERT_EQ(found.size(), expected.size());
  for (size_t n = 0; n < found.size(); ++n) {
    EXPECT_EQ(std::get<0>(found[n]), std::get<0>(expected[n]));
    EXPECT_EQ(std::get<1>(found[n]), std::get<1>(expected[n]));
    EXPECT_NEAR(std::get<2>(found[n]), std::get<2>(expected[n]), 1e-12);
  }
  EXPECT_GT(periodic, 0);
}

// 2.3: one y bin; 3.4: three bins (the smallest wrapping stencil); 8: the seed's depth.
INSTANTIATE_TEST_SUITE_P(Depths, CellListDepth, ::testing::Values(2.3, 3.4, 5.0, 8.0));

// ---------------------------------------------------------------- relaxation

/// Solid fraction of p in a width x depth x height box.
double solid_fraction(const Particles& p, double box_volume) {
  double solid = 0;
  for (double d : p.diameter) solid += kPi * d * d * d / 6;
  return solid / box_volume;
}

/// A jittered FCC set: cubic cells of edge s filling the box, every centre
/// displaced by a uniform random amount in [-jitter, jitter] per axis,
/// diameters 0.9..1.1 (fixed seed); phi is that of the lattice's own height
/// (<= height). With jitter 0.3 d the lattice order is gone
/// at the scale of the overlaps (up to ~0.6 d).
Particles jittered_fcc(double width, double depth, double height, double phi, double jitter, unsigned seed,
                       double* lattice_height = nullptr) {
  const double edge = std::cbrt(4 * (kPi / 6) * 1.01 / phi);  // 4 spheres of mean d^3 = 1.01 per cube
  const int nx = std::max(1, int(std::lround(width / edge))), ny = std::max(1, int(std::lround(depth / edge)));
  const double sx = width / nx, sy = depth / ny;
  const double sz = 4 * (kPi / 6) * 1.01 / (phi * sx * sy);  // cube height giving phi exactly (mean)
  const int nz = std::max(1, int(height / sz));
  if (lattice_height) *lattice_height = nz * sz;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1), diameter(0.9, 1.1);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  Particles p;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& b : basis) {
          const double y = (j + b[1] + 0.25) * sy + jitter * u(rng);
          p.add((i + b[0] + 0.25) * sx + jitter * u(rng), y - depth * std::floor(y / depth),
                (k + b[2] + 0.25) * sz + jitter * u(rng), diameter(rng), std::int64_t(p.size()));
        }
  return p;
}

/// Relaxes p one sweep at a time for `max_sweeps`, checking that the badness
/// falls every sweep; returns the first sweep after which the largest overlap
/// is under 0.01 d (-1: never) and prints the history.
int sweeps_to_hundredth(Particles& p, double width, double depth, int max_sweeps, const char* label) {
  OverlapRelaxation relaxation(box(width, depth));
  RelaxationParams one_sweep;
  one_sweep.sweeps = 1;
  const OverlapMeasure start = relaxation.measure(p);
  double badness = start.badness, max_overlap = start.max_overlap;
  int reached = -1;
  for (int sweep = 1; sweep <= max_sweeps; ++sweep) {
    const RelaxationReport r = relaxation.relax(p, one_sweep);
    EXPECT_EQ(r.sweeps, 1);
    EXPECT_NEAR(r.badness_before, badness, 1e-9 * badness);
    EXPECT_LT(r.badness_after, r.badness_before) << label << ": badness rose in sweep " << sweep;
    badness = r.badness_after, max_overlap = r.max_overlap_after;
    if (reached < 0 && max_overlap < 0.01) reached = sweep;
  }
  std::printf("%s: %zu particles, %ld contacts, max overlap %.3f d, badness %.4g d^2 -> after %d sweeps %.4f d, "
              "%.3g d^2 (x %.2g); under 0.01 d after %d sweeps\n",
              label, p.size(), start.contacts, start.max_overlap, start.badness, max_sweeps, max_overlap, badness,
              badness / start.badness, reached);
  return reached;
}

constexpr double kWidth = 20.0, kDepth = 8.0, kHeight = 12.0;

// Verification 2: a random set at phi 0.55 with overlaps up to ~0.6 d.
TEST(OverlapRelaxation, JitteredSetAtPhi055ClearsWithin50Sweeps) {
  double filled = 0;
  Particles p = jittered_fcc(kWidth, kDepth, kHeight, 0.55, 0.3, 12345, &filled);
  EXPECT_NEAR(solid_fraction(p, kWidth * kDepth * filled), 0.55, 0.01);
  std::printf("jittered set: phi %.3f (measured in its lattice height %.2f d)\n",
              solid_fraction(p, kWidth * kDepth * filled), filled);
  const int reached = sweeps_to_hundredth(p, kWidth, kDepth, 50, "jittered phi 0.55");
  EXPECT_GT(reached, 0);
  EXPECT_LE(reached, 50);

  // The multi-sweep call stops at its tolerance after the same number of sweeps.
  Particles q = jittered_fcc(kWidth, kDepth, kHeight, 0.55, 0.3, 12345);
  OverlapRelaxation relaxation(box(kWidth, kDepth));
  RelaxationParams params;
  params.sweeps = 50;
  params.tolerance = 0.01;
  const RelaxationReport r = relaxation.relax(q, params);
  EXPECT_EQ(r.sweeps, reached);
  EXPECT_LT(r.max_overlap_after, 0.01);
  EXPECT_LT(r.badness_after, 1e-4 * r.badness_before);
}

/// Uniformly random centres (no structure at all): n spheres in the box.
Particles uniform_set(double phi, unsigned seed) {
  return random_set(size_t(phi * kWidth * kDepth * kHeight / (1.01 * kPi / 6)), kWidth, kDepth, kHeight, seed);
}

// Uniformly random centres at phi 0.35: clears within 50 sweeps.
TEST(OverlapRelaxation, UniformRandomSetAtPhi035ClearsWithin50Sweeps) {
  Particles p = uniform_set(0.35, 777);
  const int reached = sweeps_to_hundredth(p, kWidth, kDepth, 50, "uniform phi 0.35");
  EXPECT_GT(reached, 0);
  EXPECT_LE(reached, 50);
}

// Uniformly random centres at phi 0.55 (near-coincident spheres, chains of
// contacts that must buckle): the badness still falls every sweep, but the
// slow modes of the contact network leave ~0.1 d overlaps after 50 sweeps
// (measured: 0.12 d at 50, 0.075 d at 100, under 0.01 d after ~400). Guard the
// measured rate so a regression shows.
TEST(OverlapRelaxation, UniformRandomSetAtPhi055BadnessFallsEverySweep) {
  Particles p = uniform_set(0.55, 12345);
  sweeps_to_hundredth(p, kWidth, kDepth, 50, "uniform phi 0.55");
  OverlapRelaxation relaxation(box(kWidth, kDepth));
  const OverlapMeasure m = relaxation.measure(p);
  EXPECT_LT(m.max_overlap, 0.15);
  EXPECT_LT(m.badness, 2.5);
}

TEST(OverlapRelaxation, PairMovesByExactJacobiDisplacement) {
  const double a = 0.8, depth = 8.0;
  OverlapRelaxation relaxation(box(20.0, depth));
  RelaxationParams params;
  params.a = a;
  params.sweeps = 1;
  // Generic normal, away from every wall; the second pair straddles the periodic seam.
  const double nx = 2 / 7.0, ny = 3 / 7.0, nz = 6 / 7.0, gap = 0.7, z = 1.0 - gap;
  Particles p;
  p.add(5.0, 4.0, 5.0, 1.0, 0);
  p.add(5.0 + gap * nx, 4.0 + gap * ny, 5.0 + gap * nz, 1.0, 1);
  p.add(12.0, depth - 0.1, 5.0, 1.0, 2);
  p.add(12.0 + gap * nx, gap * ny - 0.1, 5.0 + gap * nz, 1.0, 3);
  const RelaxationReport r = relaxation.relax(p, params);
  EXPECT_EQ(r.contacts_before, 2);
  EXPECT_NEAR(r.max_overlap_before, z, 1e-12);
  EXPECT_NEAR(r.badness_before, 2 * z * z, 1e-12);
  const double s = 0.5 * a * z;  // each moves a z / 2 along the normal
  EXPECT_NEAR(p.x[0], 5.0 - s * nx, 1e-12);
  EXPECT_NEAR(p.y[0], 4.0 - s * ny, 1e-12);
  EXPECT_NEAR(p.z[0], 5.0 - s * nz, 1e-12);
  EXPECT_NEAR(p.x[1], 5.0 + (gap + s) * nx, 1e-12);
  EXPECT_NEAR(p.z[1], 5.0 + (gap + s) * nz, 1e-12);
  // Across the seam: y wrapped back into [0, depth).
  EXPECT_NEAR(p.y[2], depth - 0.1 - s * ny, 1e-12);
  EXPECT_NEAR(p.y[3], gap * ny - 0.1 + s * ny, 1e-12);
  // Ends (1 - a) z from touching.
  EXPECT_NEAR(r.max_overlap_after, (1 - a) * z, 1e-12);
  EXPECT_NEAR(r.badness_after, 2 * std::pow((1 - a) * z, 2), 1e-12);

  // An active particle against an inactive one takes the whole a z.
  Particles q;
  q.add(5.0, 4.0, 5.0, 1.0, 0);
  q.add(5.0 + gap, 4.0, 5.0, 1.0, 1);
  const std::vector<std::uint8_t> active = {0, 1};
  relaxation.relax(q, params, active);
  EXPECT_EQ(q.x[0], 5.0);
  EXPECT_NEAR(q.x[1], 5.0 + gap + a * z, 1e-12);
}

TEST(OverlapRelaxation, WallsBaseOrificeAndPlatePushAlone) {
  const double a = 0.8, width = 20.0;
  WallGeometry w = box(width, 8.0);
  w.orifice_open = true;
  w.slot_x0 = 9.0, w.slot_x1 = 11.0;
  RelaxationParams params;
  params.a = a;
  params.sweeps = 1;
  // Each particle alone against one wall, far from the others (diameter 1).
  Particles p;
  p.add(0.3, 1.0, 5.0, 1.0, 0);           // left wall, overlap 0.2
  p.add(width - 0.4, 2.0, 5.0, 1.0, 1);   // right wall, overlap 0.1
  p.add(4.0, 3.0, 0.35, 1.0, 2);          // closed base, overlap 0.15
  p.add(10.0, 4.0, 0.35, 1.0, 3);         // over the open slot: no base
  p.add(9.3, 5.0, 0.0, 1.0, 4);           // on the slot's edge line: 0.3 from edge x0
  p.add(10.0, 6.0, -2.0, 1.0, 5);         // falling through the slot, clear of everything
  Particles start = p;
  OverlapRelaxation relaxation(w);
  relaxation.relax(p, params);
  EXPECT_NEAR(p.x[0], 0.3 + a * 0.2, 1e-12);
  EXPECT_NEAR(p.x[1], width - 0.4 - a * 0.1, 1e-12);
  EXPECT_NEAR(p.z[2], 0.35 + a * 0.15, 1e-12);
  EXPECT_EQ(p.z[3], 0.35) << "the base must not push over the open orifice";
  EXPECT_NEAR(p.x[4], 9.3 + a * 0.2, 1e-12);  // pushed off the edge along +x
  EXPECT_EQ(p.z[4], 0.0);
  EXPECT_EQ(p.z[5], -2.0);
  for (size_t i = 0; i < p.size(); ++i) EXPECT_EQ(p.y[i], start.y[i]);

  // The same particle over the closed orifice is pushed up.
  w.orifice_open = false;
  relaxation.set_walls(w);
  Particles closed = start;
  relaxation.relax(closed, params);
  EXPECT_NEAR(closed.z[3], 0.35 + a * 0.15, 1e-12);

  // Plate x in [14, 18], top z_p = 3.
  w.plate_present = true;
  w.plate_x_min = 14.0, w.plate_x_max = 18.0, w.plate_z = 3.0;
  relaxation.set_walls(w);
  Particles q;
  q.add(16.0, 1.0, 3.3, 1.0, 0);   // on the top face: overlap 0.2, up
  q.add(13.8, 3.0, 1.0, 1.0, 1);   // beside it: overlap 0.3, out along -x (the base is also under it: z = 1 clear)
  q.add(14.1, 5.0, 2.0, 1.0, 2);   // inside, nearest free face x_min (0.1 away): overlap 0.6, along -x
  q.add(16.0, 7.0, 2.6, 1.0, 3);   // inside, nearest free face the top (0.4 away): overlap 0.9, up
  relaxation.relax(q, params);
  EXPECT_NEAR(q.z[0], 3.3 + a * 0.2, 1e-12);
  EXPECT_NEAR(q.x[1], 13.8 - a * 0.3, 1e-12);
  EXPECT_NEAR(q.x[2], 14.1 - a * 0.6, 1e-12);
  EXPECT_NEAR(q.z[3], 2.6 + a * 0.9, 1e-12);
  EXPECT_EQ(q.x[3], 16.0);

  // Plate down at z_p = 0: over it the plate replaces the base (pushed once, not twice).
  w.plate_z = 0.0;
  relaxation.set_walls(w);
  Particles low;
  low.add(16.0, 1.0, 0.3, 1.0, 0);
  relaxation.relax(low, params);
  EXPECT_NEAR(low.z[0], 0.3 + a * 0.2, 1e-12);
}

}  // namespace
}  // namespace granflow

namespace granflow {
namespace {

TEST(OverlapRelaxationMask, MaskedSweepsMatchABruteForceJacobi) {
  // Only particles in the left quarter are active, so the bins of the rest are
  // not paired with each other: the result must still be exactly the
  // documented rule, computed here pair by pair over all N^2 pairs.
  const double W = 20.0, depth = 5.0;
  const Particles start = random_set(600, W, depth, 8.0, 7);
  std::vector<std::uint8_t> active(start.size());
  for (size_t n = 0; n < start.size(); ++n) active[n] = start.x[n] < 5.0;
  RelaxationParams params;
  params.sweeps = 3;
  OverlapRelaxation masked(box(W, depth));
  Particles got = start;
  masked.relax(got, params, active);

  Particles want = start;
  const size_t N = want.size();
  test::brute_force_sweeps(want, active, W, depth, params.a, params.sweeps);
  double worst = 0;
  for (size_t n = 0; n < N; ++n) {
    if (!active[n]) {
      ASSERT_EQ(got.x[n], start.x[n]);
      ASSERT_EQ(got.z[n], start.z[n]);
    }
    worst = std::max({worst, std::abs(got.x[n] - want.x[n]), std::abs(got.z[n] - want.z[n])});
  }
  std::printf("masked sweeps vs brute force: largest difference %.2e d\n", worst);
  EXPECT_LT(worst, 1e-9);
}

}  // namespace
}  // namespace granflow
