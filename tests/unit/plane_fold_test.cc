// The one-layer (ny = 1) path of the continuum kernels against the general
// 3-D path. Every shipped scene is quasi-2-D, one cell deep in y, where a
// cell's 8 corners are 4 nodes (corner (a, 1, c) is node (a, 0, c)); the
// kernels then visit each node once with the y-pair folded (weight 2, y
// derivatives exactly 0). Here a plane-strain state on a ny = 1 grid is
// compared with the same state mirrored onto a ny = 2 grid of the same depth
// (every node and cell copied to both y layers), where the kernels take the
// general path over 8 distinct corners. The two differ only in summation
// order: to ~1e-12 relative, the node mass and force of a ny = 1 node equal the
// sum over its two ny = 2 nodes (each ny = 2 cell holds half the volume), and
// gradients, velocities, stress and phi are equal.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "model/continuum/continuum_solver.hh"
#include "model/continuum/discrete_operators.hh"
#include "model/continuum/transport.hh"
#include "model/grid.hh"
#include "model/scene.hh"

namespace granflow {
namespace {

constexpr double kTolerance = 1e-12;

/// A draining silo section 8 x 6 cells, filled to 4.4 cells, depth 2 h: ny = 1
/// (hy = 2 h) or ny = 2 (hy = h; both take the same steps, spacing h).
Scene silo(int y_layers) {
  Scene s;
  s.name = "plane_fold";
  const double h = 2.5;
  s.container.width = 8 * h;
  s.container.depth = 2 * h;
  s.container.height = 6 * h;
  s.grid.h = h;
  s.grid.y_layers = y_layers;
  s.material.fill_height = 4.4 * h;
  s.material.phi = 0.6;
  // Local: the nonlocal CG's Jacobi preconditioner sees the y neighbours of
  // ny = 2 and stops at other iterates (its operator has no y-pair to fold).
  s.material.rheology = "local";
  s.walls.mu = 0.4;
  s.walls.base_mu = 0.4;
  s.orifice.center = 4 * h;
  s.orifice.width = 2 * h;
  s.orifice.open = true;
  return s;
}

/// A random plane-strain state on `one` (ny = 1), mirrored onto `two` (ny = 2).
void seed_mirrored(ContinuumSolver& one, ContinuumSolver& two) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Grid& g1 = one.grid();
  const Grid& g2 = two.grid();
  ContinuumState& s1 = one.state();
  ContinuumState& s2 = two.state();
  for (int k = 0; k <= g1.nz; ++k)
    for (int i = 0; i <= g1.nx; ++i)
      for (int q = 0; q < 3; ++q) {
        const double u = 0.1 * unit(rng);
        s1.velocity[3 * g1.node(i, 0, k) + q] = u;
        for (int j = 0; j < 2; ++j) s2.velocity[3 * g2.node(i, j, k) + q] = u;
      }
  for (int k = 0; k < g1.nz; ++k)
    for (int i = 0; i < g1.nx; ++i) {
      const size_t c1 = g1.cell(i, 0, k);
      const double phi = 0.58 + 0.03 * unit(rng), p = 20.0 * (1.0 + 0.5 * unit(rng));
      double sigma[6];
      for (int q = 0; q < 6; ++q) sigma[q] = (q < 3 ? -p : 0.0) + 0.2 * p * unit(rng);
      s1.phi[c1] = phi;
      std::copy_n(sigma, 6, &s1.stress[6 * c1]);
      for (int j = 0; j < 2; ++j) {
        const size_t c2 = g2.cell(i, j, k);
        s2.phi[c2] = phi;
        std::copy_n(sigma, 6, &s2.stress[6 * c2]);
      }
    }
}

/// Largest |a - b| over the nodes relative to the largest |a|: a = the ny = 1
/// field, b = the sum over the two y-nodes of the ny = 2 field (`summed`, for
/// mass and force), else each of them.
double node_difference(const Grid& g1, const std::vector<double>& one, const Grid& g2, const std::vector<double>& two,
                       int components, bool summed) {
  double diff = 0, scale = 0;
  for (int k = 0; k <= g1.nz; ++k)
    for (int i = 0; i <= g1.nx; ++i)
      for (int q = 0; q < components; ++q) {
        const double a = one[components * g1.node(i, 0, k) + q];
        const double b0 = two[components * g2.node(i, 0, k) + q], b1 = two[components * g2.node(i, 1, k) + q];
        diff = summed ? std::max(diff, std::abs(a - (b0 + b1)))
                      : std::max({diff, std::abs(a - b0), std::abs(a - b1)});
        scale = std::max(scale, std::abs(a));
      }
  return scale > 0 ? diff / scale : diff;
}

/// The same over the cells (each ny = 1 cell against both of its ny = 2 cells).
double cell_difference(const Grid& g1, const std::vector<double>& one, const Grid& g2, const std::vector<double>& two,
                       int components) {
  double diff = 0, scale = 0;
  for (int k = 0; k < g1.nz; ++k)
    for (int i = 0; i < g1.nx; ++i)
      for (int q = 0; q < components; ++q) {
        const double a = one[components * g1.cell(i, 0, k) + q];
        for (int j = 0; j < 2; ++j) diff = std::max(diff, std::abs(a - two[components * g2.cell(i, j, k) + q]));
        scale = std::max(scale, std::abs(a));
      }
  return scale > 0 ? diff / scale : diff;
}

/// Expects `difference` below kTolerance and prints it (the margin is the point).
void expect_close(double difference, const std::string& what) {
  std::printf("  %-56s %.2g\n", what.c_str(), difference);
  EXPECT_LT(difference, kTolerance) << what;
}

std::vector<double> minus(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> d(a.size());
  for (size_t n = 0; n < a.size(); ++n) d[n] = a[n] - b[n];
  return d;
}

TEST(PlaneFold, CellIndexInvertsCell) {
  for (int ny : {1, 3}) {
    Grid g;
    g.nx = 5;
    g.ny = ny;
    g.nz = 4;
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          int ci = -1, cj = -1, ck = -1;
          g.cell_ijk(g.cell(i, j, k), ci, cj, ck);
          EXPECT_TRUE(ci == i && cj == j && ck == k) << "ny " << ny << ": cell (" << i << ", " << j << ", " << k << ")";
        }
  }
}

TEST(PlaneFold, OperatorsMatchTheGeneralPath) {
  ContinuumSolver one(silo(1)), two(silo(2));
  const Grid& g1 = one.grid();
  const Grid& g2 = two.grid();
  ASSERT_EQ(g1.ny, 1);
  ASSERT_EQ(g2.ny, 2);
  seed_mirrored(one, two);
  const std::vector<double>& u1 = one.state().velocity;
  const std::vector<double>& u2 = two.state().velocity;

  // Velocity gradient (the strain rate of every cell's stress update).
  double diff = 0, scale = 0;
  for (int k = 0; k < g1.nz; ++k)
    for (int i = 0; i < g1.nx; ++i) {
      double l1[9], l2[9];
      velocity_gradient(g1, u1, i, 0, k, l1);
      for (int a = 0; a < 3; ++a) EXPECT_EQ(l1[3 * a + 1], 0.0) << "d/dy of a plane cell is exactly 0";
      for (int j = 0; j < 2; ++j) {
        velocity_gradient(g2, u2, i, j, k, l2);
        for (int q = 0; q < 9; ++q) diff = std::max(diff, std::abs(l1[q] - l2[q]));
      }
      for (int q = 0; q < 9; ++q) scale = std::max(scale, std::abs(l1[q]));
    }
  expect_close(diff / scale, "velocity_gradient");

  // Internal force of one cell's stress: the plane solver's terms
  // (plane_force_terms at the cell's 4 corners) against the general form on
  // ny = 2, the cell (i, 0, k) of half the volume, twice (both y cells).
  for (int k : {0, 3}) {
    std::vector<double> f1(3 * g1.nodes(), 0.0), f2(3 * g2.nodes(), 0.0);
    const size_t c = g1.cell(3, 0, k);
    const double no_viscous[6] = {0, 0, 0, 0, 0, 0};
    const PlaneForceTerms t = plane_force_terms(&one.state().stress[6 * c], no_viscous, -g1.cell_volume() / (2.0 * g1.h));
    const auto corners = plane_corners(g1, 3, k);
    for (int corner = 0; corner < 4; ++corner)
      for (int a = 0; a < 3; ++a) f1[3 * corners[corner] + a] += plane_corner_force(t, corner, a);
    const Eigen::Matrix3d sigma = stress_matrix(one.state().stress, c);
    for (int j = 0; j < 2; ++j) add_internal_force(g2, sigma, g2.cell_volume(), 3, j, k, f2);
    expect_close(node_difference(g1, f1, g2, f2, 3, true), "plane_force_terms, k = " + std::to_string(k));
  }

  // Cell-centre velocities.
  expect_close(cell_difference(g1, cell_velocities(g1, u1), g2, cell_velocities(g2, u2), 3), "cell_velocities");
}

TEST(PlaneFold, PhasesMatchTheGeneralPath) {
  ContinuumSolver one(silo(1)), two(silo(2));
  const Grid& g1 = one.grid();
  const Grid& g2 = two.grid();
  ASSERT_EQ(one.dt(), two.dt());
  seed_mirrored(one, two);
  const ContinuumState& s1 = one.state();
  const ContinuumState& s2 = two.state();
  // Three steps, each phase's change compared (the change, not the field: a
  // fold error in a small increment would hide in the field).
  for (int step = 0; step < 3; ++step) {
    SCOPED_TRACE(step);
    std::printf("step %d\n", step);
    std::vector<double> before1 = s1.velocity, before2 = s2.velocity;
    one.update_velocity(false);
    two.update_velocity(false);
    expect_close(node_difference(g1, s1.node_mass, g2, s2.node_mass, 1, true), "node mass");
    expect_close(node_difference(g1, s1.force, g2, s2.force, 3, true), "node force");
    expect_close(node_difference(g1, minus(s1.velocity, before1), g2, minus(s2.velocity, before2), 3, false),
                 "update_velocity: velocity change");

    before1 = s1.velocity;
    before2 = s2.velocity;
    one.apply_constraints();
    two.apply_constraints();
    expect_close(node_difference(g1, minus(s1.velocity, before1), g2, minus(s2.velocity, before2), 3, false),
                 "apply_constraints (walls, hourglass, extension): change");

    before1 = s1.stress;
    before2 = s2.stress;
    one.update_stress(false);
    two.update_stress(false);
    expect_close(cell_difference(g1, minus(s1.stress, before1), g2, minus(s2.stress, before2), 6),
                 "update_stress: stress change");

    before1 = s1.phi;
    before2 = s2.phi;
    std::vector<double> level_set_before = s1.level_set;
    one.transport();
    two.transport();
    double phi_change = 0, level_set_change = 0;
    for (size_t c = 0; c < g1.cells(); ++c) {
      phi_change = std::max(phi_change, std::abs(s1.phi[c] - before1[c]));
      level_set_change = std::max(level_set_change, std::abs(s1.level_set[c] - level_set_before[c]));
    }
    std::printf("  (largest change: phi %.2g, level set %.2g)\n", phi_change, level_set_change);
    expect_close(cell_difference(g1, minus(s1.phi, before1), g2, minus(s2.phi, before2), 1), "transport: phi change");
    expect_close(cell_difference(g1, s1.level_set, g2, s2.level_set, 1), "transport: level set");
  }
}

}  // namespace
}  // namespace granflow
