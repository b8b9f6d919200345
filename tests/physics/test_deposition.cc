// Verification 3 of issue 3 (deposition) and the node-to-particle interpolation:
// - sum over cells of phi * cell volume equals the total particle volume to
//   1e-9 relative: random particles, particles exactly on cell faces, on and
//   near the walls, the base, the top and the periodic seam;
// - a uniform lattice commensurate with the grid deposits a uniform phi in the
//   interior (cloud-in-cell weights are a partition of unity);
// - interpolation of node values reproduces a linear field exactly.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "model/discrete/deposition.hh"
#include "model/worker_pool.hh"

namespace granflow {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// |sum phi V_cell - sum V_p| / sum V_p.
double conservation_error(const Grid& g, const Particles& p) {
  std::vector<double> phi;
  deposit_volume_fraction(g, p, phi);
  EXPECT_EQ(phi.size(), g.cells());
  double deposited = 0;
  for (double f : phi) deposited += f * g.cell_volume();
  return std::abs(deposited - p.volume()) / p.volume();
}

TEST(Deposition, TotalVolumeIsConservedEverywhere) {
  const double width = 20.0, depth = 8.0, height = 30.0;
  for (int layers : {1, 3}) {
    const Grid g = Grid::for_container(width, depth, height, 2.5, layers);
    std::mt19937_64 rng(2024);
    std::uniform_real_distribution<double> u(0, 1);
    Particles random, faces, edges;
    for (int n = 0; n < 5000; ++n)
      random.add(width * u(rng), depth * u(rng), height * u(rng), 0.9 + 0.2 * u(rng), n);
    // Exactly on cell faces (x = i h, y = j hy, z = k h), all combinations.
    for (int k = 0; k <= g.nz; ++k)
      for (int j = 0; j <= g.ny; ++j)
        for (int i = 0; i <= g.nx; ++i) faces.add(i * g.h, j * g.hy, k * g.h, 1.0, faces.size());
    // Touching, cutting and just outside the walls, base, top and the periodic seam.
    for (double x : {0.0, 1e-12, 0.5, width - 0.5, width - 1e-12, width, -0.01, width + 0.01})
      for (double y : {0.0, 1e-13, depth - 1e-13, depth, -1e-9, 0.5 * depth})
        for (double z : {0.0, 0.5, 0.499, g.height() - 0.5, g.height(), -0.2})
          edges.add(x, y, z, 1.1, edges.size());
    const double e_random = conservation_error(g, random), e_faces = conservation_error(g, faces);
    const double e_edges = conservation_error(g, edges);
    std::printf("%d y layers: relative volume error random %.2e, on faces %.2e, at walls/base/seam %.2e\n", layers,
                e_random, e_faces, e_edges);
    EXPECT_LT(e_random, 1e-9);
    EXPECT_LT(e_faces, 1e-9);
    EXPECT_LT(e_edges, 1e-9);
  }
}

TEST(Deposition, BandsOfRowsOnAPoolGiveTheSerialBits) {
  // Issue 11: the deposition runs on the worker pool by bands of cell rows;
  // every cell must get the serial sum's bits for any thread count. Particles
  // everywhere, also below the base and above the top (folded onto the end rows).
  const double width = 30.0, depth = 8.0, height = 40.0;
  const Grid g = Grid::for_container(width, depth, height, 2.5, 3);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  Particles p;
  for (int n = 0; n < 20000; ++n)
    p.add(width * u(rng), depth * u(rng), -1.0 + (height + 2.0) * u(rng) * u(rng), 0.9 + 0.2 * u(rng), n);
  std::vector<double> serial;
  deposit_volume_fraction(g, p, serial);
  for (int threads : {2, 3, 7}) {
    WorkerPool pool(threads);
    std::vector<double> pooled;
    deposit_volume_fraction(g, p, pooled, &pool);
    ASSERT_EQ(pooled.size(), serial.size());
    size_t differing = 0;
    for (size_t c = 0; c < serial.size(); ++c) differing += pooled[c] != serial[c];
    std::printf("%d threads: %zu of %zu cells differ from the serial deposition\n", threads, differing, serial.size());
    EXPECT_EQ(differing, 0u);
  }
}

TEST(Deposition, UniformLatticeGivesUniformInteriorPhi) {
  const double width = 20.0, depth = 8.0, height = 20.0;
  const Grid g = Grid::for_container(width, depth, height, 2.5, 4);
  // Simple cubic lattice of spacing h / 2 (hy / 2 in y), offset a quarter cell.
  const double sx = g.h / 2, sy = g.hy / 2, d = 1.1;
  Particles p;
  for (double z = sx / 2; z < g.height(); z += sx)
    for (double y = sy / 2; y < depth; y += sy)
      for (double x = sx / 2; x < width; x += sx) p.add(x, y, z, d, p.size());
  std::vector<double> phi;
  deposit_volume_fraction(g, p, phi);
  const double expected = kPi * d * d * d / 6 / (sx * sy * sx);
  double worst = 0;
  for (int k = 1; k < g.nz - 1; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 1; i < g.nx - 1; ++i) worst = std::max(worst, std::abs(phi[g.cell(i, j, k)] - expected));
  std::printf("lattice phi %.6f, largest interior deviation %.2e\n", expected, worst);
  EXPECT_LT(worst, 1e-12);
}

TEST(Deposition, InterpolationReproducesLinearFields) {
  const double width = 20.0, depth = 8.0, height = 15.0;
  const Grid g = Grid::for_container(width, depth, height, 2.5, 4);
  // u(x, y, z) = (1 + 2x + 3z, -x + 0.5z + 0.25y, 4 - z): linear; the y term is
  // exact away from the periodic seam (between nodes ny - 1 and ny = 0).
  auto field = [](double x, double y, double z) {
    return std::array<double, 3>{1 + 2 * x + 3 * z, -x + 0.5 * z + 0.25 * y, 4 - z};
  };
  std::vector<double> nodes(3 * g.nodes());
  for (int k = 0; k <= g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i <= g.nx; ++i) {
        const auto f = field(g.node_x(i), j * g.hy, g.node_z(k));
        for (int c = 0; c < 3; ++c) nodes[3 * g.node(i, j, k) + c] = f[c];
      }
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(0, 1);
  Particles p;
  const double y_top = (g.ny - 1) * g.hy;  // last node before the seam
  for (int n = 0; n < 2000; ++n) p.add(width * u(rng), y_top * u(rng), g.height() * u(rng), 1.0, n);
  for (int i = 0; i <= g.nx; ++i) p.add(g.node_x(i), 0.0, g.node_z(g.nz), 1.0, p.size());  // on nodes and the top
  p.add(0.0, y_top, 0.0, 1.0, p.size());
  ParticleVectors out;
  interpolate_nodes(g, nodes, p, out);
  double worst = 0;
  for (size_t n = 0; n < p.size(); ++n) {
    const auto f = field(p.x[n], p.y[n], p.z[n]);
    worst = std::max({worst, std::abs(out.x[n] - f[0]), std::abs(out.y[n] - f[1]), std::abs(out.z[n] - f[2])});
  }
  std::printf("linear field: largest interpolation error %.2e\n", worst);
  EXPECT_LT(worst, 1e-12);

  // Across the seam a y-independent field is still exact.
  Particles seam;
  for (double y : {y_top + 0.3, depth - 1e-12, depth, -0.4}) seam.add(7.3, y, 4.1, 1.0, seam.size());
  interpolate_nodes(g, nodes, seam, out);
  for (size_t n = 0; n < seam.size(); ++n) {
    const auto f = field(seam.x[n], 0, seam.z[n]);
    EXPECT_NEAR(out.x[n], f[0], 1e-12);
    EXPECT_NEAR(out.z[n], f[2], 1e-12);
  }
}

}  // namespace
}  // namespace granflow
