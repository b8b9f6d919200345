// Discrete operators of the Wilkins layout: the velocity gradient at a cell
// centre from its 8 corner nodes, and its adjoint, the internal force that a
// cell's stress puts on those nodes. Being adjoint (f = -G^T sigma V), the pair
// conserves energy: stress power sum_c V sigma:L equals -sum_n f.u exactly.
//
// Corner (a, b, c) in {0,1}^3 of cell (i, j, k) is node (i+a, j+b, k+c); its
// gradient weights are w = ((2a-1)/(4h), (2b-1)/(4hy), (2c-1)/(4h)), so that
//   du/dx at the centre = sum over corners of w_x u_corner
// (the mean of the four x-differences across the cell). With ny = 1 the two
// y-corners are the same node, their weights cancel and d/dy = 0: plane strain.
//
// The plane path (ny = 1, every shipped scene): corner (a, 1, c) is node
// (a, 0, c), so the kernels visit the 4 distinct nodes (plane_corners) once,
// each standing for its y-pair of corners: a sum over the pair is twice the
// node's term (x and z weights +-1/(2h)) and the y-weights cancel exactly
// (du/dy = 0, no y-force from sigma_ay). The general path (ny > 1) visits all 8.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "model/double_pair.hh"
#include "model/grid.hh"

namespace granflow {

/// The 8 corner node indices of cell (i, j, k), in the order a + 2b + 4c.
std::array<size_t, 8> cell_corners(const Grid& g, int i, int j, int k);

/// The 4 distinct corner nodes of cell (i, 0, k) of a one-layer grid (ny = 1),
/// in the order a + 2c (corner (a, b, c) of cell_corners is plane corner a + 2c).
std::array<size_t, 4> plane_corners(const Grid& g, int i, int k);

/// The velocities of the 8 corners of one cell, in corner order (a + 2b + 4c).
using CornerVelocities = std::array<Eigen::Vector3d, 8>;

/// Gathers the corner velocities of cell (i, j, k).
CornerVelocities gather_corners(const Grid& g, const std::vector<double>& velocity, int i, int j, int k);

/// Velocity gradient L_ab = du_a/dx_b at the cell centre from its corner velocities, 1/tau.
Eigen::Matrix3d velocity_gradient(const Grid& g, const CornerVelocities& u);

/// Velocity gradient L_ab = du_a/dx_b at the centre of cell (i, j, k), 1/tau.
Eigen::Matrix3d velocity_gradient(const Grid& g, const std::vector<double>& velocity, int i, int j, int k);

/// Velocity gradient at the centre of cell (i, j, k), row-major: L[3 a + b] =
/// du_a/dx_b, 1/tau (the same sums as the Eigen form, in the same order).
void velocity_gradient(const Grid& g, const std::vector<double>& velocity, int i, int j, int k, double L[9]);

/// The same for cell (i, 0, k) of a one-layer grid (ny = 1): du/dy = 0.
void plane_velocity_gradient(const Grid& g, const std::vector<double>& velocity, int i, int k, double L[9]);

/// Velocity at the centre of cell (i, j, k): mean of the corner nodes.
Eigen::Vector3d cell_centre_velocity(const Grid& g, const std::vector<double>& velocity, int i, int j, int k);

/// Stress of cell `cell` (6 per cell, xx yy zz yz xz xy) as a symmetric matrix.
Eigen::Matrix3d stress_matrix(const std::vector<double>& stress, size_t cell);
/// Stores the symmetric matrix `sigma` as the 6 components of cell `cell`.
void store_stress(std::vector<double>& stress, size_t cell, const Eigen::Matrix3d& sigma);

/// The cells of node (i, k) of a one-layer grid (ny = 1) that lie inside the
/// grid, in cell order, each with the node's plane corner in it (a + 2c, as
/// plane_corners): visit(cell, corner) for (i-1, k-1) corner 3, (i, k-1)
/// corner 2, (i-1, k) corner 1, (i, k) corner 0. A node's sum over them in
/// this order adds the same terms in the same order as a loop over the cells
/// adding to their corners, so it has the same bits, without the chain of
/// stores and reloads that loop makes through the nodes two cells share.
template <class Visit>
void for_plane_node_cells(const Grid& g, int i, int k, Visit&& visit);

/// The internal force terms of a plane cell (ny = 1): gx = -V sigma e_x / (2h),
/// gz = -V sigma e_z / (2h), sigma = stress + viscous (6 components each, xx yy
/// zz yz xz xy) held by volume V; scale = -V / (2h). Corner a + 2c of the cell
/// takes plane_corner_force(t, corner, axis) = (a ? gx : -gx) + (c ? gz : -gz).
struct PlaneForceTerms {
  double gx[3], gz[3];
};
PlaneForceTerms plane_force_terms(const double stress[6], const double viscous[6], double scale);
double plane_corner_force(const PlaneForceTerms& t, int corner, int axis);

/// Adds the internal force of stress `sigma` held by volume `volume` of cell
/// (i, j, k) to the node forces: f_corner -= volume * sigma * w_corner. The
/// solver's plane path (ny = 1) gathers plane_force_terms per node instead.
void add_internal_force(const Grid& g, const Eigen::Matrix3d& sigma, double volume, int i, int j, int k,
                        std::vector<double>& force);

// ---- definitions: inline, these run once per cell (or corner) per step ----


inline std::array<size_t, 8> cell_corners(const Grid& g, int i, int j, int k) {
  // Node index = (k * ny + j) * (nx + 1) + i; the y neighbour wraps at ny.
  const size_t row = size_t(g.nx + 1), plane = row * g.ny;
  const size_t j0 = size_t(j) * row, j1 = size_t(j + 1 == g.ny ? 0 : j + 1) * row;
  const size_t k0 = size_t(k) * plane, k1 = k0 + plane;
  const size_t i0 = size_t(i), i1 = i0 + 1;
  return {k0 + j0 + i0, k0 + j0 + i1, k0 + j1 + i0, k0 + j1 + i1,
          k1 + j0 + i0, k1 + j0 + i1, k1 + j1 + i0, k1 + j1 + i1};
}

inline std::array<size_t, 4> plane_corners(const Grid& g, int i, int k) {
  const size_t row = size_t(g.nx + 1), n0 = size_t(k) * row + size_t(i);
  return {n0, n0 + 1, n0 + row, n0 + row + 1};
}

inline CornerVelocities gather_corners(const Grid& g, const std::vector<double>& velocity, int i, int j, int k) {
  const auto n = cell_corners(g, i, j, k);
  CornerVelocities u;
  for (int corner = 0; corner < 8; ++corner) u[corner] = Eigen::Map<const Eigen::Vector3d>(&velocity[3 * n[corner]]);
  return u;
}

inline Eigen::Matrix3d velocity_gradient(const Grid& g, const CornerVelocities& u) {
  // Sums of the corner velocities with the sign of each axis' weight.
  Eigen::Vector3d dx = Eigen::Vector3d::Zero(), dy = Eigen::Vector3d::Zero(), dz = Eigen::Vector3d::Zero();
  for (int corner = 0; corner < 8; ++corner) {
    (corner & 1 ? dx += u[corner] : dx -= u[corner]);
    (corner & 2 ? dy += u[corner] : dy -= u[corner]);
    (corner & 4 ? dz += u[corner] : dz -= u[corner]);
  }
  Eigen::Matrix3d L;
  L.col(0) = dx / (4.0 * g.h);
  L.col(1) = dy / (4.0 * g.hy);
  L.col(2) = dz / (4.0 * g.h);
  return L;
}

inline Eigen::Matrix3d velocity_gradient(const Grid& g, const std::vector<double>& velocity, int i, int j, int k) {
  return velocity_gradient(g, gather_corners(g, velocity, i, j, k));
}

inline void plane_velocity_gradient(const Grid& g, const std::vector<double>& velocity, int i, int k, double L[9]) {
  // du/dx = sum over the 4 nodes of (2a-1) u / (2h) (each node is a y-pair of
  // corners of weight 1/(4h)), du/dz likewise, du/dy = 0 exactly. The x and z
  // derivatives of each component are divided as a pair (double_pair.hh).
  const auto n = plane_corners(g, i, k);
  const double w = 2.0 * g.h;
  const DoublePair width = make_pair_of(w, w);
#pragma GCC unroll 3
  for (int a = 0; a < 3; ++a) {
    const double u00 = velocity[3 * n[0] + a], u10 = velocity[3 * n[1] + a];
    const double u01 = velocity[3 * n[2] + a], u11 = velocity[3 * n[3] + a];
    const DoublePair d = make_pair_of((u10 - u00) + (u11 - u01), (u01 - u00) + (u11 - u10)) / width;
    L[3 * a] = d[0];
    L[3 * a + 1] = 0.0;
    L[3 * a + 2] = d[1];
  }
}

inline void velocity_gradient(const Grid& g, const std::vector<double>& velocity, int i, int j, int k, double L[9]) {
  if (g.ny == 1) {
    plane_velocity_gradient(g, velocity, i, k, L);
    return;
  }
  const auto n = cell_corners(g, i, j, k);
  double dx[3] = {0.0, 0.0, 0.0}, dy[3] = {0.0, 0.0, 0.0}, dz[3] = {0.0, 0.0, 0.0};
#pragma GCC unroll 8
  for (int corner = 0; corner < 8; ++corner) {
    const double* u = &velocity[3 * n[corner]];
#pragma GCC unroll 3
    for (int a = 0; a < 3; ++a) {
      (corner & 1 ? dx[a] += u[a] : dx[a] -= u[a]);
      (corner & 2 ? dy[a] += u[a] : dy[a] -= u[a]);
      (corner & 4 ? dz[a] += u[a] : dz[a] -= u[a]);
    }
  }
  const double wx = 4.0 * g.h, wy = 4.0 * g.hy;
#pragma GCC unroll 3
  for (int a = 0; a < 3; ++a) {
    L[3 * a] = dx[a] / wx;
    L[3 * a + 1] = dy[a] / wy;
    L[3 * a + 2] = dz[a] / wx;
  }
}

inline Eigen::Vector3d cell_centre_velocity(const Grid& g, const std::vector<double>& velocity, int i, int j, int k) {
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  for (size_t node : cell_corners(g, i, j, k)) u += Eigen::Map<const Eigen::Vector3d>(&velocity[3 * node]);
  return u / 8.0;
}

inline Eigen::Matrix3d stress_matrix(const std::vector<double>& stress, size_t cell) {
  const double* s = &stress[6 * cell];
  Eigen::Matrix3d m;
  m << s[0], s[5], s[4],  //
      s[5], s[1], s[3],   //
      s[4], s[3], s[2];
  return m;
}

inline void store_stress(std::vector<double>& stress, size_t cell, const Eigen::Matrix3d& m) {
  double* s = &stress[6 * cell];
  s[0] = m(0, 0);
  s[1] = m(1, 1);
  s[2] = m(2, 2);
  s[3] = 0.5 * (m(1, 2) + m(2, 1));
  s[4] = 0.5 * (m(0, 2) + m(2, 0));
  s[5] = 0.5 * (m(0, 1) + m(1, 0));
}

template <class Visit>
inline void for_plane_node_cells(const Grid& g, int i, int k, Visit&& visit) {
  const size_t c = size_t(k) * g.nx + i;  // cell (i, k), or where it would be
  if (k > 0) {
    if (i > 0) visit(c - g.nx - 1, 3);
    if (i < g.nx) visit(c - g.nx, 2);
  }
  if (k < g.nz) {
    if (i > 0) visit(c - 1, 1);
    if (i < g.nx) visit(c, 0);
  }
}

inline PlaneForceTerms plane_force_terms(const double stress[6], const double viscous[6], double scale) {
  // sigma(a, 0) = (xx, xy, xz), sigma(a, 2) = (xz, yz, zz).
  const double xx = stress[0] + viscous[0], zz = stress[2] + viscous[2], yz = stress[3] + viscous[3];
  const double xz = stress[4] + viscous[4], xy = stress[5] + viscous[5];
  return {{scale * xx, scale * xy, scale * xz}, {scale * xz, scale * yz, scale * zz}};
}

inline double plane_corner_force(const PlaneForceTerms& t, int corner, int axis) {
  return (corner & 1 ? t.gx[axis] : -t.gx[axis]) + (corner & 2 ? t.gz[axis] : -t.gz[axis]);
}

inline void add_internal_force(const Grid& g, const Eigen::Matrix3d& sigma, double volume, int i, int j, int k,
                               std::vector<double>& force) {
  // f_corner = -V sigma w_corner, w = (+-1/(4h), +-1/(4hy), +-1/(4h)): the three
  // signed columns of sigma scaled once, then added with each corner's signs.
  const double cx = -volume / (4.0 * g.h), cy = -volume / (4.0 * g.hy);
  double fx[3], fy[3], fz[3];
#pragma GCC unroll 3
  for (int a = 0; a < 3; ++a) {
    fx[a] = cx * sigma(a, 0);
    fy[a] = cy * sigma(a, 1);
    fz[a] = cx * sigma(a, 2);
  }
  const auto n = cell_corners(g, i, j, k);
#pragma GCC unroll 8
  for (int corner = 0; corner < 8; ++corner) {
    const bool top = corner & 4;
    double* f = &force[3 * n[corner]];
#pragma GCC unroll 3
    for (int a = 0; a < 3; ++a) f[a] += (corner & 1 ? fx[a] : -fx[a]) + (corner & 2 ? fy[a] : -fy[a]) + (top ? fz[a] : -fz[a]);
  }
}

}  // namespace granflow
