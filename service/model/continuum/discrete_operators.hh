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
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "model/grid.hh"

namespace granflow {

/// The 8 corner node indices of cell (i, j, k), in the order a + 2b + 4c.
std::array<size_t, 8> cell_corners(const Grid& g, int i, int j, int k);

/// The velocities of the 8 corners of one cell, in corner order (a + 2b + 4c).
using CornerVelocities = std::array<Eigen::Vector3d, 8>;

/// Gathers the corner velocities of cell (i, j, k).
CornerVelocities gather_corners(const Grid& g, const std::vector<double>& velocity, int i, int j, int k);

/// Velocity gradient L_ab = du_a/dx_b at the cell centre from its corner velocities, 1/tau.
Eigen::Matrix3d velocity_gradient(const Grid& g, const CornerVelocities& u);

/// Velocity gradient L_ab = du_a/dx_b at the centre of cell (i, j, k), 1/tau.
Eigen::Matrix3d velocity_gradient(const Grid& g, const std::vector<double>& velocity, int i, int j, int k);

/// Velocity at the centre of cell (i, j, k): mean of the corner nodes.
Eigen::Vector3d cell_centre_velocity(const Grid& g, const std::vector<double>& velocity, int i, int j, int k);

/// Stress of cell `cell` (6 per cell, xx yy zz yz xz xy) as a symmetric matrix.
Eigen::Matrix3d stress_matrix(const std::vector<double>& stress, size_t cell);
/// Stores the symmetric matrix `sigma` as the 6 components of cell `cell`.
void store_stress(std::vector<double>& stress, size_t cell, const Eigen::Matrix3d& sigma);

/// Adds the internal force of stress `sigma` held by volume `volume` of cell
/// (i, j, k) (a ghost cell below the base for k = -1: only its k = 0 corners
/// exist) to the node forces: f_corner -= volume * sigma * w_corner.
void add_internal_force(const Grid& g, const Eigen::Matrix3d& sigma, double volume, int i, int j, int k,
                        std::vector<double>& force);

}  // namespace granflow
