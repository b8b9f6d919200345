// Issue 11: the relaxation's shortcuts change the cost, not the result.
// - A relaxation on the worker pool has the serial bits, and a pair list built
//   on the pool (each row on its own) the serial build's arrays.
// - The pair list with a skin (pair_list.hh), kept across sweeps and calls
//   while it holds every touching pair (no particle moved half the skin, or
//   the few that did have all their contacts listed), relaxes exactly as a
//   brute-force O(N^2) Jacobi sweep (to 1e-12 d), both while it is reused and
//   after it is rebuilt.
// - The cell strain (cell_strain.hh) vanishes for a rigid translation and
//   rotation and measures a shear; the active set it selects (strained cells
//   plus one cell around them) relaxes the particles exactly as relaxing all
//   of them, when the skipped particles had no overlap.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <span>
#include <vector>

#include "model/discrete/cell_strain.hh"
#include "model/grid.hh"
#include "model/discrete/overlap_relaxation.hh"
#include "model/discrete/pair_list.hh"
#include "model/packing/packing_generator.hh"
#include "model/worker_pool.hh"
#include "particle_sets.hh"

namespace granflow {
namespace {

using test::box;
using test::random_set;

using test::brute_force_sweeps;

/// Largest coordinate difference, y taken periodically, d.
double largest_difference(const Particles& a, const Particles& b, double depth) {
  double worst = 0;
  for (size_t n = 0; n < a.size(); ++n) {
    double dy = std::abs(a.y[n] - b.y[n]);
    dy = std::min(dy, depth - dy);
    worst = std::max({worst, std::abs(a.x[n] - b.x[n]), dy, std::abs(a.z[n] - b.z[n])});
  }
  return worst;
}

/// Moves every particle by a random displacement of length `step` (fixed seed).
void jiggle(Particles& p, double step, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  for (size_t n = 0; n < p.size(); ++n) {
    double v[3] = {g(rng), g(rng), g(rng)};
    const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    p.x[n] += step * v[0] / len, p.y[n] += step * v[1] / len, p.z[n] += step * v[2] / len;
  }
}

TEST(PairListSkin, RelaxesAsTheBruteForceSweepWhileReusedAndAfterARebuild) {
  const double W = 16.0, depth = 5.0, skin = 0.3;
  Particles got = random_set(500, W, depth, 10.0, 11);
  Particles want = got;
  const std::vector<std::uint8_t> all(got.size(), 1);
  RelaxationParams params;
  params.sweeps = 5;
  OverlapRelaxation relaxation(box(W, depth), skin);

  // Call 1: the list is built once; the sweeps move particles, some past half the skin.
  relaxation.relax(got, params);
  brute_force_sweeps(want, all, W, depth, params.a, params.sweeps);
  const double first = largest_difference(got, want, depth);
  const long builds_first = relaxation.pair_list().builds();

  // Call 2: everything moved by 0.1 d (< skin / 2) from where call 1 left it; a
  // list still valid is reused.
  jiggle(got, 0.1, 3), jiggle(want, 0.1, 3);
  relaxation.relax(got, params);
  brute_force_sweeps(want, all, W, depth, params.a, params.sweeps);
  const double second = largest_difference(got, want, depth);
  const long builds_second = relaxation.pair_list().builds();

  // Call 3: moved by 0.4 d (> skin / 2): the list must be rebuilt.
  jiggle(got, 0.4, 4), jiggle(want, 0.4, 4);
  relaxation.relax(got, params);
  brute_force_sweeps(want, all, W, depth, params.a, params.sweeps);
  const double third = largest_difference(got, want, depth);
  const long builds_third = relaxation.pair_list().builds();
  // Nothing moved since: the list is kept.
  relaxation.measure(got);
  EXPECT_EQ(relaxation.pair_list().builds(), builds_third);

  std::printf("pair list (skin %.1f d, %zu pairs) vs brute force: %.2e, %.2e, %.2e d; builds %ld, %ld, %ld\n", skin,
              relaxation.pair_list().pairs(), first, second, third, builds_first, builds_second, builds_third);
  EXPECT_LT(first, 1e-12);
  EXPECT_LT(second, 1e-12);
  EXPECT_LT(third, 1e-12);
  EXPECT_GT(builds_third, builds_second);  // the big move rebuilt the list
}

TEST(PairListSkin, MaskedRelaxationReusesTheListAsTheBruteForceSweep) {
  // Inactive particles push active ones but do not move; the list is reused
  // across three calls with small moves of the active particles only.
  const double W = 20.0, depth = 4.0;
  Particles got = random_set(600, W, depth, 8.0, 7);
  Particles want = got;
  std::vector<std::uint8_t> active(got.size());
  for (size_t n = 0; n < got.size(); ++n) active[n] = got.x[n] < 8.0;
  RelaxationParams params;
  params.sweeps = 3;
  OverlapRelaxation relaxation(box(W, depth), 0.5);
  for (int call = 0; call < 3; ++call) {
    relaxation.relax(got, params, active);
    brute_force_sweeps(want, active, W, depth, params.a, params.sweeps);
  }
  const double worst = largest_difference(got, want, depth);
  std::printf("masked, 3 calls: largest difference %.2e d, %ld builds\n", worst, relaxation.pair_list().builds());
  EXPECT_LT(worst, 1e-12);
}

TEST(PairListSkin, AListBuiltOnAPoolRelaxesWithTheSerialBits) {
  // The cell list's copies, the half-skin check and the sweeps run on the
  // worker pool: the list, and the relaxation on it, must have the same bits
  // for any thread count. 5000
  // particles (10 blocks of slots), half of them active, two calls.
  const double W = 40.0, depth = 6.0;
  const Particles start = random_set(5000, W, depth, 30.0, 21);
  std::vector<std::uint8_t> active(start.size());
  for (size_t n = 0; n < start.size(); ++n) active[n] = start.x[n] < 0.5 * W;
  RelaxationParams params;
  params.sweeps = 4;
  OverlapRelaxation serial_relaxation(box(W, depth));
  Particles serial = start;
  for (int call = 0; call < 2; ++call) serial_relaxation.relax(serial, params, active);
  for (int threads : {2, 3}) {
    WorkerPool pool(threads);
    OverlapRelaxation pooled_relaxation(box(W, depth));
    pooled_relaxation.set_pool(&pool);
    Particles pooled = start;
    for (int call = 0; call < 2; ++call) pooled_relaxation.relax(pooled, params, active);
    size_t differing = 0;
    for (size_t n = 0; n < start.size(); ++n)
      differing += pooled.x[n] != serial.x[n] || pooled.y[n] != serial.y[n] || pooled.z[n] != serial.z[n];
    std::printf("%d threads: %zu pairs (serial %zu), %zu particles differ from the serial relaxation\n", threads,
                pooled_relaxation.pair_list().pairs(), serial_relaxation.pair_list().pairs(), differing);
    EXPECT_EQ(pooled_relaxation.pair_list().pairs(), serial_relaxation.pair_list().pairs());
    EXPECT_EQ(differing, 0u);
  }
}

TEST(PairListSkin, ARowByRowBuildOnAPoolGivesTheSerialArrays) {
  // A real packing (30 x 8 d, filled to 16 d), carried a little: with 2 or more
  // threads the list's rows are searched one by one on the pool (every pair
  // from both sides), serially as a half list transposed into rows. start_ and
  // neighbour_ must be the same arrays, with every particle listed and with a
  // partial mask (an unlisted particle's row holds only its listed partners).
  PackingRequest request;
  request.width = 30, request.depth = 8, request.fill_height = 16, request.seed = 3;
  Particles p = generate_packing(request);
  jiggle(p, 0.05, 9);
  std::vector<std::uint8_t> partial(p.size());
  for (size_t n = 0; n < p.size(); ++n) partial[n] = (p.x[n] > 7 && p.x[n] < 15) || n % 17 == 0;
  const double skin = 0.3;
  for (const bool all : {true, false}) {
    const std::span<const std::uint8_t> listed = all ? std::span<const std::uint8_t>() : partial;
    PairList serial(request.width, request.depth, skin);
    serial.build(p, listed);
    const std::vector<std::uint32_t> start(serial.starts(), serial.starts() + serial.size() + 1);
    const std::vector<std::uint32_t> neighbour(serial.neighbours(), serial.neighbours() + start.back());
    for (int threads : {2, 3, 7}) {
      WorkerPool pool(threads);
      PairList pooled(request.width, request.depth, skin);
      pooled.build(p, listed, &pool);
      ASSERT_EQ(pooled.size(), serial.size());
      const std::vector<std::uint32_t> pooled_start(pooled.starts(), pooled.starts() + pooled.size() + 1);
      ASSERT_EQ(pooled_start.back(), start.back());
      const std::vector<std::uint32_t> pooled_neighbour(pooled.neighbours(), pooled.neighbours() + start.back());
      size_t rows_differing = 0;
      for (size_t s = 0; s < serial.size(); ++s)
        rows_differing += pooled_start[s + 1] != start[s + 1] ||
                          !std::equal(neighbour.begin() + start[s], neighbour.begin() + start[s + 1],
                                      pooled_neighbour.begin() + pooled_start[s]);
      std::printf("%s, %d threads: %zu particles, %zu pairs, %zu rows differ from the serial build\n",
                  all ? "all listed" : "partly listed", threads, p.size(), serial.pairs(), rows_differing);
      EXPECT_EQ(rows_differing, 0u);
      EXPECT_TRUE(pooled_start == start);
      EXPECT_TRUE(pooled_neighbour == neighbour);
    }
  }
}

TEST(PairListSkin, AFewFarMoversKeepTheListExactlyWhileTheirContactsAreListed) {
  // still_complete() against the truth, an O(N^2) search for a touching pair
  // with a listed particle that the list does not hold: a real packing, every
  // or part of it listed, 1 to 12 particles moved 0.16 to 0.4 d (beyond half
  // the skin; to 1.2 d in every third trial), the rest up to 0.15 d; then 40
  // jumps (one particle onto another 4-6 d away, or two 8-10 d apart onto each
  // other above the pile: out of the bins around each other's built position).
  // Both answers must occur.
  PackingRequest request;
  request.width = 20, request.depth = 6, request.fill_height = 12, request.seed = 5;
  const Particles packing = generate_packing(request);
  const double skin = 0.3, depth = request.depth;
  std::vector<std::uint8_t> partial(packing.size());
  for (size_t n = 0; n < packing.size(); ++n) partial[n] = packing.x[n] < 12 || n % 5 == 0;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0, 1);
  int kept = 0, rebuilt = 0;
  const auto pick = [&] { return size_t(u(rng) * double(packing.size())) % packing.size(); };
  for (int trial = 0; trial < 160; ++trial) {
    const bool all = trial % 2 == 0;
    const std::span<const std::uint8_t> listed = all ? std::span<const std::uint8_t>() : partial;
    PairList pairs(request.width, depth, skin);
    pairs.build(packing, listed);
    Particles moved = packing;
    jiggle(moved, 0.15 * u(rng), 100 + trial);
    int far = 0;
    if (trial < 120) {
      far = 1 + int(12 * u(rng));
      for (int f = 0; f < far; ++f) {
        const size_t i = pick();
        const double step = 0.16 + (trial % 3 == 0 ? 1.04 : 0.24) * u(rng), a = 2 * 3.14159265358979 * u(rng);
        const double c = 2 * u(rng) - 1, sxy = std::sqrt(1 - c * c);
        moved.x[i] = packing.x[i] + step * sxy * std::cos(a), moved.y[i] = packing.y[i] + step * sxy * std::sin(a);
        moved.z[i] = packing.z[i] + step * c;
      }
    } else {
      // A jump of i onto j, 4-6 d away (out of the bins around i's built
      // position), or (odd trials) of both, 8-10 d apart, to touch each other
      // 2 d above the pile (where only the other far one can meet them).
      size_t i = pick(), j = pick();
      const double lo = trial % 2 == 0 ? 4.0 : 8.0;
      for (double d = 0; d < lo || d > lo + 2;) {
        i = pick(), j = pick();
        d = std::hypot(packing.x[j] - packing.x[i], packing.z[j] - packing.z[i]);
      }
      const double reach = 0.5 * (packing.diameter[i] + packing.diameter[j]) - 0.05;
      if (trial % 2 == 0) {
        const double ex = packing.x[i] - packing.x[j], ez = packing.z[i] - packing.z[j], len = std::hypot(ex, ez);
        moved.x[i] = packing.x[j] + reach * ex / len, moved.z[i] = packing.z[j] + reach * ez / len;
        moved.y[i] = packing.y[j];
      } else {
        const double top = *std::max_element(packing.z.begin(), packing.z.end()) + 2;
        const double cx = 0.5 * request.width;
        moved.x[i] = cx - 0.5 * reach, moved.x[j] = cx + 0.5 * reach, moved.z[i] = moved.z[j] = top;
        moved.y[i] = moved.y[j] = 0.5 * depth;
      }
      far = trial % 2 == 0 ? 1 : 2;
    }
    // Slot positions (y wrapped).
    const size_t n = pairs.size();
    std::vector<double> x(n), y(n), z(n);
    for (size_t s = 0; s < n; ++s) {
      const size_t i = pairs.index(s);
      x[s] = moved.x[i], y[s] = moved.y[i] - depth * std::floor(moved.y[i] / depth), z[s] = moved.z[i];
    }
    // The truth: every touching pair with a listed particle is in its rows.
    bool complete = true;
    for (size_t a = 0; a < n && complete; ++a)
      for (size_t b = a + 1; b < n; ++b) {
        const size_t i = pairs.index(a), j = pairs.index(b);
        if (!all && !partial[i] && !partial[j]) continue;
        const double dx = x[b] - x[a], dz = z[b] - z[a];
        double dy = y[b] - y[a];
        dy -= depth * std::round(dy / depth);
        const double reach = 0.5 * (packing.diameter[i] + packing.diameter[j]);
        if (dx * dx + dy * dy + dz * dz >= reach * reach) continue;
        const std::uint32_t* row = pairs.neighbours() + pairs.starts()[a];
        const std::uint32_t* row_end = pairs.neighbours() + pairs.starts()[a + 1];
        if (std::find(row, row_end, std::uint32_t(b)) == row_end) {
          complete = false;
          break;
        }
      }
    const bool answer = pairs.still_complete(x.data(), y.data(), z.data());
    EXPECT_EQ(answer, complete) << "trial " << trial << ": " << far << " far movers";
    (answer ? kept : rebuilt)++;
  }
  std::printf("%zu particles, 160 trials: the list kept %d times, rebuilt %d\n", packing.size(), kept, rebuilt);
  EXPECT_GT(kept, 10);
  EXPECT_GT(rebuilt, 10);
}

// ---------------------------------------------------------------- cell strain

/// Node field D(x) = f(node position), 3 per node.
template <class F>
std::vector<double> node_field(const Grid& g, F&& f) {
  std::vector<double> d(3 * g.nodes());
  for (int k = 0; k <= g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i <= g.nx; ++i) {
        double v[3];
        f(g.node_x(i), j * g.hy, g.node_z(k), v);
        double* out = &d[3 * g.node(i, j, k)];
        out[0] = v[0], out[1] = v[1], out[2] = v[2];
      }
  return d;
}

TEST(CellStrain, RigidMotionCreatesNoneAndAShearItsFrobeniusNorm) {
  const Grid g = Grid::for_container(20.0, 5.0, 30.0, 2.5, 1);
  std::vector<double> strain;
  // A jet carried 7 d down and 3 d across: no strain, however far.
  cell_strain(g, node_field(g, [](double, double, double, double* v) { v[0] = 3, v[1] = 0.5, v[2] = -7; }), strain);
  EXPECT_LT(*std::max_element(strain.begin(), strain.end()), 1e-14);
  // A small rotation by 0.01 rad about y (G skew): none.
  cell_strain(g, node_field(g, [](double x, double, double z, double* v) { v[0] = 0.01 * z, v[1] = 0, v[2] = -0.01 * x; }),
              strain);
  EXPECT_LT(*std::max_element(strain.begin(), strain.end()), 1e-14);
  // Simple shear D_x = gamma z: E_xz = gamma / 2, |E| = gamma / sqrt(2) in every cell.
  const double gamma = 0.04;
  cell_strain(g, node_field(g, [&](double, double, double z, double* v) { v[0] = gamma * z, v[1] = 0, v[2] = 0; }),
              strain);
  for (double e : strain) EXPECT_NEAR(e, gamma / std::sqrt(2.0), 1e-14);
}

TEST(ActiveSet, RelaxingTheStrainedCellsEqualsRelaxingAllWhenTheRestHadNoOverlap) {
  // A pile of 40 x 5 x 10 d: a lattice with 0.1 d gaps (no overlap) everywhere,
  // jittered into overlap only in a sheared band 15 < x < 20. The band's cells
  // are strained; the active set is the band plus one cell around it.
  const double W = 40.0, depth = 5.0, spacing = 1.1;
  const Grid g = Grid::for_container(W, depth, 12.5, 2.5, 1);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  Particles start;
  std::int64_t id = 0;
  for (double z = 0.55; z < 10; z += spacing)
    for (double y = 0.5; y < depth - 0.5; y += spacing)
      for (double x = 0.55; x < W - 0.5; x += spacing) {
        const bool band = x > 15.0 && x < 20.0;
        const double jx = band ? 0.12 * u(rng) : 0, jz = band ? 0.12 * u(rng) : 0;
        start.add(x + jx, y, std::max(0.5, z + jz), 1.0, id++);
      }
  // Strain: a shear D_z = 0.05 (x - 15) inside the band only.
  const std::vector<double> displacement = node_field(g, [](double x, double, double, double* v) {
    v[0] = 0, v[1] = 0, v[2] = x > 15.0 && x < 20.0 ? 0.05 * (x - 15.0) : (x >= 20.0 ? 0.25 : 0.0);
  });
  std::vector<double> strain;
  cell_strain(g, displacement, strain);
  std::vector<std::uint8_t> cells, active;
  relaxed_cells(g, strain, 0.01, cells);
  const size_t n_active = particles_in_cells(g, start, cells, active);

  RelaxationParams params;
  params.sweeps = 5;
  OverlapRelaxation full_relaxation(box(W, depth)), active_relaxation(box(W, depth));
  Particles full = start, partial = start;
  full_relaxation.relax(full, params);
  active_relaxation.relax(partial, params, active);

  // The premise: the full relaxation did not move the skipped particles (they had no overlap).
  size_t skipped_moved = 0;
  for (size_t n = 0; n < start.size(); ++n)
    if (!active[n] && (full.x[n] != start.x[n] || full.z[n] != start.z[n] || full.y[n] != start.y[n])) ++skipped_moved;
  const double worst = largest_difference(full, partial, depth);
  std::printf("active set: %zu of %zu particles, %zu skipped ones moved by the full relaxation; difference %.2e d\n",
              n_active, start.size(), skipped_moved, worst);
  EXPECT_GT(n_active, 0u);
  EXPECT_LT(n_active, start.size() / 2);
  EXPECT_EQ(skipped_moved, 0u);
  EXPECT_LT(worst, 1e-12);
}

}  // namespace
}  // namespace granflow
