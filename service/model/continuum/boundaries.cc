#include "model/continuum/boundaries.hh"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granflow {

namespace {
double overlap(double a0, double a1, double b0, double b1) { return std::max(0.0, std::min(a1, b1) - std::max(a0, b0)); }
}  // namespace

Boundaries::Boundaries(const Grid& grid, const Scene& scene)
    : grid_(grid), orifice_(scene.orifice), push_(scene.push), walls_(scene.walls), gravity_(scene.physics.gravity) {}

double Boundaries::open_fraction(const ContinuumState& state, double x0, double x1) const {
  if (!state.orifice_open || x1 <= x0) return 0.0;
  const double half = 0.5 * state.orifice_width;
  const double slot0 = orifice_.center - half, slot1 = orifice_.center + half;
  double open = overlap(x0, x1, slot0, slot1);
  // A raised plate covers the part of the slot under it.
  if (has_plate() && state.plate_height > 0)
    open -= overlap(std::max(x0, slot0), std::min(x1, slot1), push_.x_min, push_.x_max);
  return std::max(0.0, open) / (x1 - x0);
}

double Boundaries::node_open_fraction(const ContinuumState& state, int i) const {
  const double x = grid_.node_x(i);
  return open_fraction(state, std::max(0.0, x - 0.5 * grid_.h), std::min(grid_.width(), x + 0.5 * grid_.h));
}

double Boundaries::face_open_fraction(const ContinuumState& state, int i) const {
  return open_fraction(state, grid_.node_x(i), grid_.node_x(i + 1));
}

double Boundaries::plate_coverage(double x0, double x1) const {
  if (!has_plate() || x1 <= x0) return 0.0;
  return overlap(x0, x1, push_.x_min, push_.x_max) / (x1 - x0);
}

double Boundaries::cell_solid_fraction(int i, int k, double plate_height) const {
  const double cover = plate_coverage(grid_.node_x(i), grid_.node_x(i + 1));
  if (cover == 0.0) return 0.0;
  return cover * std::clamp((plate_height - grid_.node_z(k)) / grid_.h, 0.0, 1.0);
}

void Boundaries::apply_wall(Eigen::Vector3d& u, const Eigen::Vector3d& n, const Eigen::Vector3d& w, double s,
                            double mu) {
  if (s <= 0.0) return;
  const Eigen::Vector3d relative = u - w;
  const double into_wall = relative.dot(n);  // > 0: pressing on the wall
  const Eigen::Vector3d tangential = relative - into_wall * n;
  u -= s * into_wall * n;  // normal velocity -> wall's (blended by s)
  const double normal_impulse = s * into_wall;  // per unit mass; > 0 compressive
  const double slip = tangential.norm();
  if (slip == 0.0) return;
  const double stick_impulse = s * slip;
  const double cap = mu * std::max(normal_impulse, 0.0);
  if (stick_impulse <= cap)
    u -= s * tangential;  // stick
  else
    u -= (cap / slip) * tangential;  // slide at the Coulomb limit
}

double Boundaries::arch_speed(const ContinuumState& state, double x) const {
  const double radius = 0.5 * (state.orifice_width - orifice_.beverloo_k);  // d
  const double r = x - orifice_.center;
  if (radius <= 0 || std::abs(r) >= radius) return 0.0;
  return std::sqrt(2.0 * gravity_ * std::sqrt(radius * radius - r * r));
}

double Boundaries::node_outflow_cap(const ContinuumState& state, int i) const {
  if (!state.orifice_open) return 0.0;
  const double x = grid_.node_x(i);
  const double x0 = std::max(0.0, x - 0.5 * grid_.h), x1 = std::min(grid_.width(), x + 0.5 * grid_.h);
  // Mean over the node's half-cells of the arch speed where the base is open
  // (midpoint rule; the sum over nodes of h * cap is the outflow per unit
  // depth and packing, whatever h).
  constexpr int kSamples = 64;
  const double step = (x1 - x0) / kSamples;
  double sum = 0;
  for (int n = 0; n < kSamples; ++n) {
    const double a = x0 + n * step;
    const double open = open_fraction(state, a, a + step);
    if (open > 0) sum += open * arch_speed(state, a + 0.5 * step);
  }
  return sum / kSamples;
}

void Boundaries::constrain_base_node(double closed, double outflow_cap, Eigen::Vector3d& u) const {
  const Eigen::Vector3d out_down(0, 0, -1), at_rest = Eigen::Vector3d::Zero();
  if (closed >= 1.0) {
    apply_wall(u, out_down, at_rest, 1.0, walls_.base_mu);
    return;
  }
  // Over the slot: material leaves no faster than it falls from the free-fall
  // arch; the part of the node over the closed base adds Coulomb friction with
  // its share of the reaction.
  if (u.z() >= -outflow_cap) return;
  const double held = -outflow_cap - u.z();  // upward impulse per unit mass, sqrt(g d)
  u.z() = -outflow_cap;
  const double slip = std::hypot(u.x(), u.y());
  if (slip == 0.0) return;
  const double reduce = std::min(slip, walls_.base_mu * closed * held);
  u.x() -= reduce * u.x() / slip;
  u.y() -= reduce * u.y() / slip;
}

const Boundaries::Columns& Boundaries::columns(const ContinuumState& state) const {
  Columns& cols = columns_;
  if (cols.valid && cols.orifice_open == state.orifice_open && cols.orifice_width == state.orifice_width &&
      cols.plate_height == state.plate_height)
    return cols;
  cols.valid = true;
  cols.constrained_valid = false;
  cols.orifice_open = state.orifice_open;
  cols.orifice_width = state.orifice_width;
  cols.plate_height = state.plate_height;
  cols.node_open.resize(grid_.nx + 1);
  cols.base_closed.resize(grid_.nx + 1);
  cols.outflow_cap.resize(grid_.nx + 1);
  cols.plate_cover.resize(grid_.nx + 1);
  for (int i = 0; i <= grid_.nx; ++i) {
    cols.node_open[i] = node_open_fraction(state, i);
    cols.base_closed[i] = 1.0 - cols.node_open[i];
    const bool uncapped = !orifice_.exit_cap && state.orifice_open;
    cols.outflow_cap[i] = cols.base_closed[i] >= 1.0 ? 0.0
                          : uncapped                  ? std::numeric_limits<double>::infinity()
                                                      : node_outflow_cap(state, i);
    const double x = grid_.node_x(i);
    cols.plate_cover[i] = plate_coverage(std::max(0.0, x - 0.5 * grid_.h), std::min(grid_.width(), x + 0.5 * grid_.h));
  }
  return cols;
}

const std::vector<char>& Boundaries::constrained_nodes(const ContinuumState& state) const {
  // A wall column, a base node not wholly over the slot, or a node at or
  // below the plate's top in a column the plate covers.
  const Columns& cols = columns(state);
  if (cols.constrained_valid) return cols.constrained;
  std::vector<char>& constrained = columns_.constrained;
  constrained.resize(grid_.nodes());
  for (int k = 0; k <= grid_.nz; ++k) {
    const bool below_plate = has_plate() && grid_.node_z(k) <= state.plate_height + 1e-9 * grid_.h;
    for (int i = 0; i <= grid_.nx; ++i) {
      const bool wall = i == 0 || i == grid_.nx;
      const bool base = k == 0 && cols.node_open[i] < 1.0;
      const char mark = wall || base || (below_plate && cols.plate_cover[i] > 0);
      for (int j = 0; j < grid_.ny; ++j) constrained[grid_.node(i, j, k)] = mark;
    }
  }
  columns_.constrained_valid = true;
  return constrained;
}

void Boundaries::constrain(ContinuumState& state) const {
  const Eigen::Vector3d out_left(-1, 0, 0), out_right(1, 0, 0), out_down(0, 0, -1);
  const Eigen::Vector3d at_rest = Eigen::Vector3d::Zero();
  const Eigen::Vector3d plate_velocity(0, 0, state.push_speed);
  const Columns& cols = columns(state);
  const std::vector<double>& base_closed = cols.base_closed;
  const std::vector<double>& outflow_cap = cols.outflow_cap;
  const std::vector<double>& plate_cover = cols.plate_cover;
  const double plate_tolerance = 1e-9 * grid_.h;
  for (int k = 0; k <= grid_.nz; ++k)
    for (int j = 0; j < grid_.ny; ++j)
      for (int i = 0; i <= grid_.nx; ++i) {
        // No wall, base or plate at this node: nothing below changes it.
        if (i > 0 && i < grid_.nx && k > 0 && !(plate_cover[i] > 0 && state.plate_height > 0)) continue;
        double* v = &state.velocity[3 * grid_.node(i, j, k)];
        Eigen::Vector3d u(v[0], v[1], v[2]);
        if (i == 0) apply_wall(u, out_left, at_rest, 1.0, walls_.mu);
        if (i == grid_.nx) apply_wall(u, out_right, at_rest, 1.0, walls_.mu);
        const double above_plate = grid_.node_z(k) - state.plate_height;  // d
        const bool in_plate = plate_cover[i] > 0 && above_plate <= plate_tolerance;
        if (in_plate && state.plate_height > 0) {
          // Inside the plate (its top and its side faces included) a node moves
          // with it: the material beside the plate slides along a rigid face.
          u = plate_velocity;
        } else {
          if (k == 0) constrain_base_node(base_closed[i], outflow_cap[i], u);
          // The plate face lies between nodes: the first node above it follows
          // the plate in proportion to how near the face is, so the material
          // between them is squeezed out smoothly as the plate rises.
          if (plate_cover[i] > 0 && state.plate_height > 0 && above_plate < grid_.h)
            apply_wall(u, out_down, plate_velocity, plate_cover[i] * (1.0 - above_plate / grid_.h), walls_.base_mu);
        }
        v[0] = u.x();
        v[1] = u.y();
        v[2] = u.z();
      }
}

}  // namespace granflow
