// The coarse graining of the deposited phi along x (model/discrete/coarse_graining.hh):
// each pass conserves every row's solid, adds variance h^2 / 2, and the pass
// count makes the width in d independent of the grid.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>

#include "model/discrete/coarse_graining.hh"

namespace granflow {
namespace {

Grid row_grid(int nx, double h) {
  Grid g;
  g.nx = nx, g.ny = 1, g.nz = 1, g.h = h, g.hy = 8;
  return g;
}

/// Sum, mean position and variance (d^2) of a row seen as a distribution over cell centres.
struct Moments {
  double sum = 0, mean = 0, variance = 0;
};
Moments moments(const Grid& g, const std::vector<double>& f) {
  Moments m;
  for (int i = 0; i < g.nx; ++i) m.sum += f[i], m.mean += f[i] * g.cell_x(i);
  m.mean /= m.sum;
  for (int i = 0; i < g.nx; ++i) m.variance += f[i] * std::pow(g.cell_x(i) - m.mean, 2);
  m.variance /= m.sum;
  return m;
}

TEST(CoarseGraining, EachPassAddsVarianceHalfHSquaredAndKeepsTheSolid) {
  const Grid g = row_grid(41, 2.5);
  std::vector<double> f(41, 0.0);
  f[20] = 1.0;  // a delta in the middle, far from the walls
  for (int pass = 1; pass <= 5; ++pass) {
    coarse_grain_along_x(g, 1, f);
    const Moments m = moments(g, f);
    EXPECT_NEAR(m.sum, 1.0, 1e-15);
    EXPECT_NEAR(m.mean, g.cell_x(20), 1e-12);
    EXPECT_NEAR(m.variance, pass * 0.5 * g.h * g.h, 1e-12) << "pass " << pass;
  }
}

TEST(CoarseGraining, TheWallsReflectSoRowsKeepTheirSolid) {
  const Grid g = row_grid(6, 2.5);
  std::vector<double> f = {0.9, 0.1, 0.5, 0.6, 0.0, 0.7};
  const double before = std::accumulate(f.begin(), f.end(), 0.0);
  coarse_grain_along_x(g, 3, f);
  EXPECT_NEAR(std::accumulate(f.begin(), f.end(), 0.0), before, 1e-15);
  // A uniform row stays uniform (the reflection adds nothing at the walls).
  std::vector<double> u(6, 0.6);
  coarse_grain_along_x(g, 4, u);
  for (double v : u) EXPECT_DOUBLE_EQ(v, 0.6);
}

TEST(CoarseGraining, ThePassCountKeepsTheWidthInDiametersOnEveryGrid) {
  // L = 1.75 d: 1 pass at h = 2.5, 4 at 1.25, 9 at 0.833: variance n h^2 / 2 within 3 % of L^2.
  EXPECT_EQ(coarse_graining_passes(1.75, 2.5), 1);
  EXPECT_EQ(coarse_graining_passes(1.75, 1.25), 4);
  EXPECT_EQ(coarse_graining_passes(1.75, 2.5 / 3), 9);
  EXPECT_EQ(coarse_graining_passes(0.0, 2.5), 0);
  for (double h : {2.5, 1.25, 2.5 / 3}) {
    const int n = coarse_graining_passes(1.75, h);
    EXPECT_NEAR(n * 0.5 * h * h, 1.75 * 1.75, 0.03 * 1.75 * 1.75) << "h = " << h;
  }
}

TEST(CoarseGraining, OnePassCutsTheCellToCellNoiseOfARowByTheTheoreticalFactor) {
  // Independent noise of rms s per cell: the raw cell-to-cell difference has
  // variance 2 s^2; after one pass it is (-f[i-2] - f[i-1] + f[i] + f[i+1]) / 4,
  // variance s^2 / 4: the rms falls by sqrt(1/8) = 0.354.
  const Grid g = row_grid(2000, 2.5);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.6, 0.01);
  std::vector<double> f(2000);
  for (double& v : f) v = noise(rng);
  auto jump_rms = [&](const std::vector<double>& r) {
    double s = 0;
    for (size_t i = 1; i < r.size(); ++i) s += std::pow(r[i] - r[i - 1], 2);
    return std::sqrt(s / double(r.size() - 1));
  };
  const double before = jump_rms(f);
  coarse_grain_along_x(g, 1, f);
  const double after = jump_rms(f);
  EXPECT_NEAR(after / before, std::sqrt(1.0 / 8.0), 0.02);
}

}  // namespace
}  // namespace granflow
