#include "model/continuum/transport.hh"

#include <algorithm>
#include <type_traits>

#include "model/continuum/discrete_operators.hh"
#include "model/double_pair.hh"

namespace granflow {

std::vector<double> cell_velocities(const Grid& g, const std::vector<double>& node_velocity) {
  std::vector<double> out;
  cell_velocities(g, node_velocity, out);
  return out;
}

namespace {
/// task(k_first, k_end) over the cell rows k (nx ny cells each), on `pool` or this thread.
template <class Task>
void for_cell_rows(const Grid& g, WorkerPool* pool, const Task& task) {
  for_row_ranges(pool, g.nz, size_t(g.nx) * g.ny, kCellBlock, task);
}
}  // namespace

void cell_velocities(const Grid& g, const std::vector<double>& node_velocity, std::vector<double>& out,
                     WorkerPool* pool) {
  out.resize(3 * g.cells());
  if (g.ny == 1) {  // plane: the mean of the 4 nodes, each a y-pair of corners (x and y as a pair)
    const double* v = node_velocity.data();
    for_cell_rows(g, pool, [&](int k_first, int k_end) {
      for (int k = k_first; k < k_end; ++k)
        for (int i = 0; i < g.nx; ++i) {
          const auto n = plane_corners(g, i, k);
          double* u = &out[3 * g.cell(i, 0, k)];
          store_pair(u, 0.25 * ((load_pair(&v[3 * n[0]]) + load_pair(&v[3 * n[1]])) +
                                (load_pair(&v[3 * n[2]]) + load_pair(&v[3 * n[3]]))));
          u[2] = 0.25 * ((v[3 * n[0] + 2] + v[3 * n[1] + 2]) + (v[3 * n[2] + 2] + v[3 * n[3] + 2]));
        }
    });
    return;
  }
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const Eigen::Vector3d u = cell_centre_velocity(g, node_velocity, i, j, k);
        const size_t c = g.cell(i, j, k);
        out[3 * c] = u.x();
        out[3 * c + 1] = u.y();
        out[3 * c + 2] = u.z();
      }
}

void advect_upwind(const Grid& g, const std::vector<double>& cell_velocity, double dt, int components,
                   std::vector<double>& field, const std::vector<char>* active_cells, std::vector<double>& old,
                   WorkerPool* pool) {
  // The old field moves to `old` and `field` is written anew, every cell (no copy of the whole field).
  old.swap(field);
  field.resize(old.size());
  const int n = components;
  const char* active = active_cells ? active_cells->data() : nullptr;
  auto is_active = [active](size_t c) { return !active || active[c]; };
  const DoublePair spacing_xz = make_pair_of(g.h, g.h);
  for_cell_rows(g, pool, [&](int k_first, int k_end) {
  for (int k = k_first; k < k_end; ++k)
    for (int j = 0; j < g.ny; ++j) {
      const size_t row = g.cell(0, j, k);
      // The rows beside in y (periodic) and z (none beyond the base or the top).
      const size_t y_minus = g.cell(0, g.wrap_y(j - 1), k), y_plus = g.cell(0, g.wrap_y(j + 1), k);
      for (int i = 0; i < g.nx; ++i) {
        const size_t c = row + i;
        if (!is_active(c)) {
          std::copy_n(&old[n * c], n, &field[n * c]);
          continue;
        }
        // Upwind neighbour along each axis, or the cell itself where there is none.
        auto take = [&](bool inside, size_t m) { return inside && is_active(m) ? m : c; };
        const double ux = cell_velocity[3 * c], uy = cell_velocity[3 * c + 1], uz = cell_velocity[3 * c + 2];
        const size_t mx = ux > 0 ? take(i > 0, c - 1) : take(i + 1 < g.nx, c + 1);
        const size_t mz = uz > 0 ? take(k > 0, c - size_t(g.nx) * g.ny) : take(k + 1 < g.nz, c + size_t(g.nx) * g.ny);
        const size_t my = g.ny > 1 ? (uy > 0 ? take(true, y_minus + i) : take(true, y_plus + i)) : c;
        const double speed_x = std::abs(ux), speed_y = std::abs(uy), speed_z = std::abs(uz);
        auto update = [&](auto with_y) {
          for (int q = 0; q < n; ++q) {
            const double v = old[n * c + q];
            // u dq/dx upwind = |u| (q_c - q_upwind) / h, the x and z terms divided as a pair.
            const DoublePair xz =
                make_pair_of(speed_x * (v - old[n * mx + q]), speed_z * (v - old[n * mz + q])) / spacing_xz;
            double rate = xz[0];
            if constexpr (with_y) rate += speed_y * (v - old[n * my + q]) / g.hy;
            rate += xz[1];
            field[n * c + q] = v - dt * rate;
          }
        };
        // A plane grid (ny = 1) has no y-neighbour (my = c): its y term is exactly 0.
        if (g.ny > 1)
          update(std::true_type{});
        else
          update(std::false_type{});
      }
    }
  });
}

PhiTransportResult advect_phi(const Grid& g, const std::vector<double>& node_velocity, const PhiTransportInput& in,
                              std::vector<double>& phi, PhiTransportScratch& scratch) {
  // The old phi moves to scratch.old; every cell of phi is written at the end.
  scratch.old.swap(phi);
  phi.resize(scratch.old.size());
  const std::vector<double>& old = scratch.old;
  auto node_u = [&](int i, int j, int k, int comp) { return node_velocity[3 * g.node(i, j, k) + comp]; };
  // Face-normal velocity: mean of the 4 nodes of the face; on a plane grid
  // (ny = 1) its y-pair of nodes is one node: the mean of the other 2 (below).
  const bool plane = g.ny == 1;
  auto ux_face = [&](int i, int j, int k) {  // x-face at x = i h of cell row (j, k)
    return 0.25 * (node_u(i, j, k, 0) + node_u(i, j + 1, k, 0) + node_u(i, j, k + 1, 0) + node_u(i, j + 1, k + 1, 0));
  };
  auto uz_face = [&](int i, int j, int k) {  // z-face at z = k h
    return 0.25 * (node_u(i, j, k, 2) + node_u(i + 1, j, k, 2) + node_u(i, j + 1, k, 2) + node_u(i + 1, j + 1, k, 2));
  };
  auto uy_face = [&](int i, int j, int k) {  // y-face at y = j hy
    return 0.25 * (node_u(i, j, k, 1) + node_u(i + 1, j, k, 1) + node_u(i, j, k + 1, 1) + node_u(i + 1, j, k + 1, 1));
  };
  // Wetted part of a face: the fill formula of level_set.hh at the face.
  auto wetted = [&](size_t a, size_t b) {
    return std::clamp(0.5 - 0.5 * (in.level_set[a] + in.level_set[b]) / g.h, 0.0, 1.0);
  };
  const double ax = g.hy * g.h, ay = g.h * g.h, az = g.h * g.hy, volume = g.cell_volume(), dt = in.dt;
  PhiTransportResult result;
  double& discharged = result.discharged;
  PhiClampTally& clamps = result.clamps;
  // Net outflow of solid volume from each cell, accumulated face by face, d^3.
  std::vector<double>& outflow = scratch.outflow;
  if (plane)
    outflow.resize(g.cells());  // every cell written below
  else
    outflow.assign(g.cells(), 0.0);
  auto flux = [&](size_t low, size_t high, double u, double area) {
    if (in.plate_before[low] >= 1.0 || in.plate_before[high] >= 1.0) return;  // a face of the solid plate
    const double upwind = u > 0 ? old[low] : old[high];
    const double f = u * upwind * wetted(low, high) * area * dt;  // volume moving low -> high
    outflow[low] += f;
    outflow[high] -= f;
  };
  if (plane) {
    // Each face's flux once (the +x and +z faces of each cell, their wetted
    // parts divided as a pair), and each cell's outflow summed in registers in
    // the order the loop below adds to it: -(z-face below), -(x-face at left),
    // +(x-face at right), +(z-face above), + base, + top.
    std::vector<double>& face = scratch.face_flux;
    face.resize(2 * g.cells());
    const size_t row = size_t(g.nx), node_row = size_t(g.nx + 1);
    const DoublePair spacing = make_pair_of(g.h, g.h), area_xz = make_pair_of(ax, az);
    auto solid_face = [&](size_t low, size_t high) {
      return in.plate_before[low] >= 1.0 || in.plate_before[high] >= 1.0;
    };
    auto u_node = [&](int i, int k, int comp) { return node_velocity[3 * (size_t(k) * node_row + i) + comp]; };
    for (int k = 0; k < g.nz; ++k)
      for (int i = 0; i < g.nx; ++i) {
        const size_t c = size_t(k) * row + i;
        const bool has_x = i + 1 < g.nx, has_z = k + 1 < g.nz;
        const size_t right = has_x ? c + 1 : c, above = has_z ? c + row : c;  // (c itself where there is no face)
        const DoublePair level_sums =
            make_pair_of(in.level_set[c] + in.level_set[right], in.level_set[c] + in.level_set[above]);
        const DoublePair wet = clamp_of(0.5 - 0.5 * level_sums / spacing, 0.0, 1.0);
        const bool flux_x = has_x && !solid_face(c, right), flux_z = has_z && !solid_face(c, above);
        // Face velocity, upwind phi and the flux u phi wet A dt of the two faces as a pair.
        const DoublePair u = 0.5 * (make_pair_of(u_node(i + 1, k, 0), u_node(i, k + 1, 2)) +
                                    make_pair_of(u_node(i + 1, k + 1, 0), u_node(i + 1, k + 1, 2)));
        const DoublePair upwind = make_pair_of(u[0] > 0 ? old[c] : old[right], u[1] > 0 ? old[c] : old[above]);
        const DoublePair f = u * upwind * wet * area_xz * dt;
        const double fx = flux_x ? f[0] : 0.0, fz = flux_z ? f[1] : 0.0;
        face[2 * c] = fx;
        face[2 * c + 1] = fz;
        double out = 0.0;
        if (k > 0 && !solid_face(c - row, c)) out -= face[2 * (c - row) + 1];
        if (i > 0 && !solid_face(c - 1, c)) out -= face[2 * (c - 1)];
        if (flux_x) out += fx;
        if (flux_z) out += fz;
        if (k == 0) {  // base: outward only, through a face over the slot (open fractions: boundaries.hh)
          const double u = 0.5 * (u_node(i, 0, 2) + u_node(i + 1, 0, 2));
          if (u < 0 && in.orifice_open(i) > 0) {
            const double f = -u * old[c] * in.fill_before[c] * az * dt;
            out += f;
            discharged += f;
          }
        }
        if (k + 1 == g.nz) {  // top: material may leave, nothing enters
          const double u = 0.5 * (u_node(i, g.nz, 2) + u_node(i + 1, g.nz, 2));
          if (u > 0) out += u * old[c] * in.fill_before[c] * az * dt;
        }
        outflow[c] = out;
      }
  } else {
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const size_t c = g.cell(i, j, k);
          if (i + 1 < g.nx) flux(c, g.cell(i + 1, j, k), ux_face(i + 1, j, k), ax);
          if (k + 1 < g.nz) flux(c, g.cell(i, j, k + 1), uz_face(i, j, k + 1), az);
          if (g.ny > 1) flux(c, g.cell(i, g.wrap_y(j + 1), k), uy_face(i, j + 1, k), ay);
          if (k == 0) {  // base: outward only, through a face over the slot
            // (its nodes' velocities already carry the open fractions: boundaries.hh)
            const double u = uz_face(i, j, 0), open = in.orifice_open(i);
            if (u < 0 && open > 0) {
              const double f = -u * old[c] * in.fill_before[c] * az * dt;
              outflow[c] += f;
              discharged += f;
            }
          }
          if (k + 1 == g.nz) {  // top: material may leave, nothing enters
            const double u = uz_face(i, j, g.nz);
            if (u > 0) outflow[c] += u * old[c] * in.fill_before[c] * az * dt;
          }
        }
  }
  // Solid volume per cell after the fluxes, in units of V. Where the plate
  // squeezes a cell faster than the fluxes empty it (it closes the cell, or
  // packs it past phi_max), the excess moves to the cell above.
  std::vector<double>& solid = scratch.solid;
  solid.resize(g.cells());
  const size_t cells = g.cells(), even = cells - cells % 2;  // two cells at a time, then the last
  for (size_t c = 0; c < even; c += 2)
    store_pair(&solid[c], load_pair(&old[c]) * load_pair(&in.fill_before[c]) - load_pair(&outflow[c]) / volume);
  for (size_t c = even; c < cells; ++c) solid[c] = old[c] * in.fill_before[c] - outflow[c] / volume;
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const size_t c = g.cell(i, j, k);
        const double room = in.phi_max * in.fill_after[c];
        const bool squeezed = in.plate_after[c] > in.plate_before[c];
        if (solid[c] <= room || (!squeezed && in.fill_after[c] <= 1e-9)) continue;
        if (k + 1 < g.nz) {
          solid[g.cell(i, j, k + 1)] += solid[c] - room;
        } else {  // the top row: nowhere to go
          clamps.capped += (solid[c] - room) * volume;
          ++clamps.capped_cells;
        }
        solid[c] = room;
      }
  // phi = solid / fill_after, the quotients of two cells divided as a pair
  // (a lane of an emptied cell divides by ~0 and goes unused).
  auto finish = [&](size_t c, double quotient) {
    if (in.fill_after[c] <= 1e-9) {  // the surface left the cell: what it held leaves the mass; phi stays
      if (solid[c] > 0) clamps.stranded += solid[c] * volume;
      else clamps.floored -= solid[c] * volume;
      phi[c] = old[c];
      return;
    }
    // Above: no cell left holding material is over its room (the excess moved up or was capped).
    if (solid[c] < 0) {
      clamps.floored -= solid[c] * volume;
      phi[c] = 0.0;
    } else {  // min: solid == room can divide to one ulp above phi_max
      phi[c] = std::min(quotient, in.phi_max);
    }
  };
  for (size_t c = 0; c < even; c += 2) {
    const DoublePair quotient = load_pair(&solid[c]) / load_pair(&in.fill_after[c]);
    finish(c, quotient[0]);
    finish(c + 1, quotient[1]);
  }
  for (size_t c = even; c < cells; ++c) finish(c, solid[c] / in.fill_after[c]);
  return result;
}

}  // namespace granflow
