#include "model/continuum/continuum_solver.hh"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "model/continuum/dilatancy.hh"
#include "model/continuum/equilibrium_damping.hh"
#include "model/continuum/discrete_operators.hh"
#include "model/errors.hh"
#include "model/verify.hh"
#include "model/continuum/level_set.hh"
#include "model/continuum/transport.hh"
#include "model/double_pair.hh"

namespace granflow {

namespace {

/// Densest random packing a cell may reach; phi is kept in [0, kPhiMax].
constexpr double kPhiMax = 0.74;
/// Below this fill a cell's phi is not solid / fill (too noisy), d^3 / d^3.
constexpr double kMinFillForPhi = 0.05;

/// Initial packing fraction at height z: the scene's profile (piecewise linear,
/// constant beyond its ends) or its uniform value.
double initial_phi(const MaterialParams& m, double z) {
  const auto& prof = m.phi_profile;
  if (prof.empty()) return m.phi;
  if (z <= prof.front().first) return prof.front().second;
  if (z >= prof.back().first) return prof.back().second;
  for (size_t n = 1; n < prof.size(); ++n)
    if (z <= prof[n].first) {
      const auto& [z0, p0] = prof[n - 1];
      const auto& [z1, p1] = prof[n];
      return z1 > z0 ? p0 + (p1 - p0) * (z - z0) / (z1 - z0) : p1;
    }
  return prof.back().second;
}

std::string node_name(const Grid& g, size_t n) {
  const int i = int(n % (g.nx + 1)), j = int((n / (g.nx + 1)) % g.ny), k = int(n / (size_t(g.nx + 1) * g.ny));
  std::ostringstream s;
  s << "node (" << i << ", " << j << ", " << k << ") at x = " << g.node_x(i) << ", z = " << g.node_z(k);
  return s.str();
}

std::string cell_name(const Grid& g, size_t c) {
  const int i = int(c % g.nx), j = int((c / g.nx) % g.ny), k = int(c / (size_t(g.nx) * g.ny));
  std::ostringstream s;
  s << "cell (" << i << ", " << j << ", " << k << ") at x = " << g.cell_x(i) << ", z = " << g.cell_z(k);
  return s.str();
}

/// Hourglass mode of plane cell (i, 0, k) (ny = 1) times `weight`: each of
/// its 4 nodes (a y-pair of corners, weight `weight` = 2 shares) takes
/// weight (u - u_linear), u_linear = mean + L (x - x_c) the cell's linear
/// field from the 4-node mean and the x-z gradient (du/dy = 0). On 4 nodes
/// that residual is the one hourglass mode: +-H with
///   H = (u00 - u10 - u01 + u11) / 4,  sign (+, -, -, +) at nodes 00, 10, 01, 11
/// (e.g. u00 - mean + (h/2) du/dx + (h/2) du/dz = H), damp_hourglass's 8-corner sum folded.
/// `mode` gets weight H per velocity component; plane corner n takes +mode (n = 0, 3) or -mode (n = 1, 2).
void plane_hourglass_mode(const Grid& g, const std::vector<double>& velocity, int i, int k, double weight,
                          double mode[3]) {
  const auto n = plane_corners(g, i, k);
#pragma GCC unroll 3
  for (int q = 0; q < 3; ++q) {
    const double u00 = velocity[3 * n[0] + q], u10 = velocity[3 * n[1] + q];
    const double u01 = velocity[3 * n[2] + q], u11 = velocity[3 * n[3] + q];
    mode[q] = weight * (0.25 * ((u00 - u10) + (u11 - u01)));
  }
}

}  // namespace

ContinuumSolver::ContinuumSolver(const Scene& scene)
    : scene_(scene),
      grid_(Grid::for_container(scene.container.width, scene.container.depth, scene.container.height, scene.grid.h,
                                scene.grid.y_layers > 0 ? scene.grid.y_layers : 1)),
      moduli_{scene.material.bulk_modulus, scene.material.shear_modulus},
      yield_(scene.yield),
      boundaries_(grid_, scene),
      state_(grid_),
      solid_fraction_(grid_.cells(), 0.0) {
  if (moduli_.bulk <= 0 || moduli_.shear <= 0)
    throw ConfigError("material.bulk_modulus and material.shear_modulus must be > 0");
  if (scene.material.rheology != "local" && scene.material.rheology != "nonlocal")
    throw ConfigError("material.rheology = \"" + scene.material.rheology + "\": must be \"local\" or \"nonlocal\"");
  nonlocal_ = scene.material.rheology == "nonlocal";
  dilatancy_ = scene.dilatancy.enabled;
  // The CFL step is at most cfl h / c_p: above the damped scheme's limit an
  // elastic region (a pile at rest) grows its fastest mode, which plastic
  // yield can cap and hide (docs/stability.md: the measured limits).
  const double z = scene.numerics.elastic_damping, cfl_limit = std::sqrt(1 + z * z) - z;
  if (scene.numerics.check_dt_limit && scene.numerics.cfl > cfl_limit) {
    std::ostringstream msg;
    msg << "numerics.cfl = " << scene.numerics.cfl << " exceeds the stability limit " << cfl_limit
        << " = sqrt(1 + z^2) - z of the elastic step for numerics.elastic_damping z = " << z
        << " (numerics.check_dt_limit = false to go past it, for stability studies)";
    throw ConfigError(msg.str());
  }
  phase_commands_ = timings_.phase("commands");
  phase_velocity_ = timings_.phase("velocity");
  phase_constraints_ = timings_.phase("constraints");
  phase_stress_ = timings_.phase("stress");
  phase_fluidity_ = timings_.phase("fluidity");
  phase_transport_ = timings_.phase("transport");
  phase_checks_ = timings_.phase("checks");

  state_.orifice_open = scene.orifice.open;
  state_.orifice_width = scene.orifice.width;
  state_.push_speed = scene.push.speed;
  for (int k = 0; k < grid_.nz; ++k)
    for (int j = 0; j < grid_.ny; ++j)
      for (int i = 0; i < grid_.nx; ++i) {
        const size_t c = grid_.cell(i, j, k);
        state_.phi[c] = std::clamp(initial_phi(scene.material, grid_.cell_z(k)), 0.0, kPhiMax);
        state_.level_set[c] = grid_.cell_z(k) - scene.material.fill_height;
      }
  mass_floor_ = 1e-9 * kSolidDensity * grid_.cell_volume();
  update_solid_fraction();
  recompute_fill();
  update_time_step(false);  // a forced step is checked when it is taken
}

// ---------------------------------------------------------------- accessors

double ContinuumSolver::time() const { return state_.time; }
long ContinuumSolver::steps() const { return state_.step; }
double ContinuumSolver::dt() const { return state_.dt; }
double ContinuumSolver::wave_speed() const { return wave_speed_; }
const std::vector<double>& ContinuumSolver::phi() const { return state_.phi; }
const std::vector<double>& ContinuumSolver::stress() const { return state_.stress; }
const std::vector<double>& ContinuumSolver::level_set() const { return state_.level_set; }
const std::vector<double>& ContinuumSolver::node_velocity() const { return state_.velocity; }
const std::vector<double>& ContinuumSolver::fill() const { return state_.fill; }
std::vector<double> ContinuumSolver::cell_velocity() const { return cell_velocities(grid_, state_.velocity); }
bool ContinuumSolver::orifice_open() const { return state_.orifice_open; }
double ContinuumSolver::push_speed() const { return state_.push_speed; }
double ContinuumSolver::plate_height() const { return state_.plate_height; }
double ContinuumSolver::discharged_mass() const { return state_.discharged_mass; }

double ContinuumSolver::total_mass() const {
  double volume = 0;
  for (size_t c = 0; c < grid_.cells(); ++c) volume += state_.phi[c] * state_.fill[c];
  return kSolidDensity * volume * grid_.cell_volume();
}

void ContinuumSolver::set_orifice_open(bool open) { state_.orifice_open = open; }
void ContinuumSolver::set_orifice_width(double width) {
  if (!(width > 0)) throw ConfigError("orifice width must be > 0");
  state_.orifice_width = width;
}
void ContinuumSolver::set_push_speed(double speed) { state_.push_speed = speed; }

bool ContinuumSolver::carries_stress(size_t c) const {
  return state_.fill[c] > 0.0 && state_.phi[c] >= scene_.yield.phi_sep;
}

void ContinuumSolver::update_solid_fraction() {
  if (!boundaries_.has_plate()) return;
  for (int k = 0; k < grid_.nz; ++k)
    for (int j = 0; j < grid_.ny; ++j)
      for (int i = 0; i < grid_.nx; ++i)
        solid_fraction_[grid_.cell(i, j, k)] = boundaries_.cell_solid_fraction(i, k, state_.plate_height);
}

void ContinuumSolver::recompute_fill() { fill_from_level_set(grid_, state_.level_set, solid_fraction_, state_.fill); }

void ContinuumSolver::mark_stress_cells() {
  stress_cell_.resize(grid_.cells());
  for_cell_blocks([&](size_t first, size_t end) {
    for (size_t c = first; c < end; ++c) stress_cell_[c] = carries_stress(c);
  });
}

void ContinuumSolver::compute_node_mass() {
  std::vector<double>& mass = state_.node_mass;
  const Grid& g = grid_;
  const double volume = g.cell_volume();
  std::vector<double>& share = cell_share_;  // 1/8 of the cell's mass, m
  share.resize(g.cells());
  for_cell_blocks([&](size_t first, size_t end) {
    for (size_t c = first; c < end; ++c) share[c] = kSolidDensity * state_.phi[c] * state_.fill[c] * volume / 8.0;
  });
  if (g.ny == 1) {  // plane: each of the 4 nodes is a y-pair of corners, 2 shares
    for_row_blocks(g.nz + 1, g.nx + 1, [&](int k_first, int k_end) {
      for (int k = k_first; k < k_end; ++k)
        for (int i = 0; i <= g.nx; ++i) {
          double sum = 0.0;
          for_plane_node_cells(g, i, k, [&](size_t c, int) {
            if (share[c] > 0) sum += 2.0 * share[c];
          });
          mass[g.node(i, 0, k)] = sum;
        }
    });
    return;
  }
  std::fill(mass.begin(), mass.end(), 0.0);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const size_t c = g.cell(i, j, k);
        if (share[c] <= 0) continue;
        for (size_t n : cell_corners(g, i, j, k)) mass[n] += share[c];
      }
}

// ---------------------------------------------------------------- time step

void ContinuumSolver::update_time_step() { update_time_step(scene_.numerics.dt > 0); }

void ContinuumSolver::update_time_step(bool forced) {
  double phi_min = kPhiMax;
  bool any = false;
  for (size_t c = 0; c < grid_.cells(); ++c)
    if (carries_stress(c)) {
      phi_min = std::min(phi_min, state_.phi[c]);
      any = true;
    }
  if (!any) phi_min = std::max(scene_.yield.phi_sep, 0.3);
  wave_speed_ = std::sqrt(moduli_.p_wave() / (kSolidDensity * phi_min));
  const double spacing = grid_.ny > 1 ? std::min(grid_.h, grid_.hy) : grid_.h;
  if (forced) {
    state_.dt = scene_.numerics.dt;
    const double z = scene_.numerics.elastic_damping;
    const double limit = (std::sqrt(1 + z * z) - z) * spacing / wave_speed_;
    if (scene_.numerics.check_dt_limit && state_.dt > limit) {
      std::ostringstream msg;
      msg << "step " << state_.step << ", t = " << state_.time << " tau: unstable time step: numerics.dt = " << state_.dt
          << " exceeds the stability limit " << limit << " tau = (sqrt(1 + z^2) - z) h / c_p with z = " << z
          << ", h = " << spacing << ", c_p = " << wave_speed_;
      throw NumericalError(msg.str());
    }
    return;
  }
  // The largest |u|^2, then one square root: sqrt is monotone and correctly
  // rounded, so sqrt(max |u|^2) is exactly the largest sqrt(|u|^2).
  double speed2_max = 0;
  for (size_t n = 0; n < grid_.nodes(); ++n)
    if (state_.node_mass[n] > mass_floor_) {
      const double* u = &state_.velocity[3 * n];
      speed2_max = std::max(speed2_max, u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    }
  state_.dt = scene_.numerics.cfl * spacing / (wave_speed_ + std::sqrt(speed2_max));
}

// ---------------------------------------------------------------- phases

template <class Task>
void ContinuumSolver::for_cell_blocks(const Task& task) const {
  for_ranges_inline(pool_, grid_.cells(), kCellBlock, task);
}

template <class Task>
void ContinuumSolver::for_row_blocks(int rows, size_t row_size, const Task& task) const {
  for_row_ranges(pool_, rows, row_size, kCellBlock, task);
}

void ContinuumSolver::update_velocity(bool frozen) {
  const Grid& g = grid_;
  const double dt = state_.dt, volume = g.cell_volume(), gravity = scene_.physics.gravity;
  mark_stress_cells();
  compute_node_mass();
  std::vector<double>& force = state_.force;
  const std::vector<double>& mass = state_.node_mass;
  // Internal force f = -sum_c V fill sigma . grad N  (div sigma at the nodes),
  // then gravity. Over the open orifice nothing lies below the base nodes: the
  // weak form's natural condition, no traction (sigma.n = 0), as at the free surface.
  if (g.ny == 1) {  // plane: each cell's terms once, then each node sums its cells'
    // Scale -V fill / (2h) of two cells divided as a pair (plane_force_terms).
    force_terms_.resize(g.cells());
    auto terms = [&](size_t c, double scale) {
      if (stress_cell_[c])
        force_terms_[c] = plane_force_terms(&state_.stress[6 * c], &state_.viscous_stress[6 * c], scale);
    };
    // Blocks of an even size, so each pair of cells stays in one block.
    static_assert(kCellBlock % 2 == 0);
    for_cell_blocks([&](size_t first, size_t end) {
      size_t c = first;
      for (; c + 1 < end; c += 2) {
        const DoublePair scale = -(volume * load_pair(&state_.fill[c])) / (2.0 * g.h);
        terms(c, scale[0]);
        terms(c + 1, scale[1]);
      }
      if (c < end) terms(c, -(volume * state_.fill[c]) / (2.0 * g.h));
    });
    for_row_blocks(g.nz + 1, g.nx + 1, [&](int k_first, int k_end) {
      for (int k = k_first; k < k_end; ++k)
        for (int i = 0; i <= g.nx; ++i) {
          // Components x and y summed as a pair, z alone (kept in registers).
          DoublePair f_xy = make_pair_of(0.0, 0.0);
          double f_z = 0.0;
          for_plane_node_cells(g, i, k, [&](size_t c, int corner) {
            if (!stress_cell_[c]) return;
            const PlaneForceTerms& t = force_terms_[c];
            const DoublePair gx = load_pair(t.gx), gz = load_pair(t.gz);
            f_xy += (corner & 1 ? gx : -gx) + (corner & 2 ? gz : -gz);
            f_z += plane_corner_force(t, corner, 2);
          });
          const size_t n = g.node(i, 0, k);
          store_pair(&force[3 * n], f_xy);
          force[3 * n + 2] = f_z - mass[n] * gravity;
        }
    });
  } else {
    std::fill(force.begin(), force.end(), 0.0);
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const size_t c = g.cell(i, j, k);
          if (!stress_cell_[c]) continue;
          const Eigen::Matrix3d sigma = stress_matrix(state_.stress, c) + stress_matrix(state_.viscous_stress, c);
          add_internal_force(g, sigma, volume * state_.fill[c], i, j, k, force);
        }
    for (size_t n = 0; n < g.nodes(); ++n) force[3 * n + 2] -= mass[n] * gravity;
  }

  // Convective acceleration (u.grad)u, upwind along each axis, from the old
  // velocity; written for the nodes holding mass (the only ones that read it).
  const std::vector<double>& u = state_.velocity;
  if (!frozen) {
    convection_.resize(3 * g.nodes());
    const size_t plane = size_t(g.nx + 1) * g.ny;
    const DoublePair spacing_xz = make_pair_of(g.h, g.h);
    for_row_blocks(g.nz + 1, plane, [&](int k_first, int k_end) {
    for (int k = k_first; k < k_end; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i <= g.nx; ++i) {
          const size_t n = g.node(i, j, k);
          if (mass[n] <= mass_floor_) continue;
          const double* un = &u[3 * n];
          // speed * upwind difference -s (u_n - u_m) / spacing along one axis,
          // m = the neighbour n + s (none beyond the walls, base and top, or without mass: 0).
          // upwind_numerator gives -s (u_n - u_m) (or 0); the x and z ones are divided as pairs.
          auto upwind_numerator = [&](double speed, bool inside, size_t m, double out[3]) {
            const int s = speed > 0 ? -1 : 1;
            if (inside && m != n && mass[m] > mass_floor_)
              for (int q = 0; q < 3; ++q) out[q] = -s * (un[q] - u[3 * m + q]);
            else
              for (int q = 0; q < 3; ++q) out[q] = 0.0;
          };
          const bool back_x = un[0] > 0, back_z = un[2] > 0;
          double num_x[3], num_z[3];
          upwind_numerator(un[0], back_x ? i > 0 : i < g.nx, back_x ? n - 1 : n + 1, num_x);
          upwind_numerator(un[2], back_z ? k > 0 : k < g.nz, back_z ? n - plane : n + plane, num_z);
          const DoublePair speed_xz = make_pair_of(un[0], un[2]);
          double* conv = &convection_[3 * n];
          for (int q = 0; q < 3; ++q) {
            const DoublePair term = speed_xz * (make_pair_of(num_x[q], num_z[q]) / spacing_xz);
            conv[q] = term[0] + term[1];
          }
          if (g.ny > 1) {  // y is periodic: the neighbour row wraps
            double num_y[3];
            upwind_numerator(un[1], true, g.node(i, j + (un[1] > 0 ? -1 : 1), k), num_y);
            for (int q = 0; q < 3; ++q) conv[q] += un[1] * (num_y[q] / g.hy);
          }
        }
    });
  }

  // u += dt (f / m - (u.grad)u), the x and y components divided as a pair.
  for_ranges_inline(pool_, g.nodes(), kCellBlock, [&](size_t first, size_t end) {
    for (size_t n = first; n < end; ++n) {
      double* un = &state_.velocity[3 * n];
      const double m = mass[n];
      if (m <= mass_floor_) {
        un[0] = un[1] = un[2] = 0.0;
        continue;
      }
      const double* f = &force[3 * n];
      const DoublePair conv_xy = frozen ? make_pair_of(0.0, 0.0) : load_pair(&convection_[3 * n]);
      const double conv_z = frozen ? 0.0 : convection_[3 * n + 2];
      store_pair(un, load_pair(un) + dt * (load_pair(f) / m - conv_xy));
      un[2] += dt * (f[2] / m - conv_z);
    }
  });
}

void ContinuumSolver::damp_hourglass() {
  const Grid& g = grid_;
  // numerics.hourglass is the fraction removed per reference step
  // dt_ref = 0.5 h / c_p (the default CFL step at rest); a step dt removes
  // 1 - (1 - hourglass)^(dt / dt_ref), so the damping per unit time, and with it
  // the solution, does not depend on the step size.
  const double spacing = g.ny > 1 ? std::min(g.h, g.hy) : g.h;
  const double dt_ref = 0.5 * spacing / wave_speed_;
  const double alpha = 1.0 - std::pow(1.0 - scene_.numerics.hourglass, state_.dt / dt_ref);
  if (alpha > 0) {
    const std::vector<char>& constrained = boundaries_.constrained_nodes(state_);
    // The node masses and cell shares of this step's update_velocity (phi and
    // fill hold still until the transport).
    const std::vector<double>& mass = state_.node_mass;
    const std::vector<double>& share = cell_share_;
    std::vector<double>& delta = hourglass_scratch_;
    if (g.ny == 1) {
      // Plane: each cell's mode from the velocities before any change, then
      // each free node sums its cells' (+-mode, for_plane_node_cells) and moves.
      delta.resize(3 * g.cells());
      for_row_blocks(g.nz, g.nx, [&](int k_first, int k_end) {
        for (int k = k_first; k < k_end; ++k)
          for (int i = 0; i < g.nx; ++i) {
            const size_t c = g.cell(i, 0, k);
            if (share[c] > 0) plane_hourglass_mode(g, state_.velocity, i, k, 2.0 * share[c], &delta[3 * c]);
          }
      });
      for_row_blocks(g.nz + 1, g.nx + 1, [&](int k_first, int k_end) {
      for (int k = k_first; k < k_end; ++k)
        for (int i = 0; i <= g.nx; ++i) {
          const size_t n = g.node(i, 0, k);
          if (mass[n] <= mass_floor_ || constrained[n]) continue;
          // Components x and y summed as a pair, z alone (kept in registers).
          DoublePair d_xy = make_pair_of(0.0, 0.0);
          double d_z = 0.0;
          for_plane_node_cells(g, i, k, [&](size_t c, int corner) {
            if (share[c] <= 0) return;
            const double* mode = &delta[3 * c];
            if (corner == 0 || corner == 3) {
              d_xy += load_pair(mode);
              d_z += mode[2];
            } else {
              d_xy -= load_pair(mode);
              d_z -= mode[2];
            }
          });
          // u -= alpha delta / m, the x and y components divided as a pair.
          double* u = &state_.velocity[3 * n];
          store_pair(u, load_pair(u) - alpha * d_xy / mass[n]);
          u[2] -= alpha * d_z / mass[n];
        }
      });
      return;
    }
    delta.assign(3 * g.nodes(), 0.0);
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i) {
          const size_t c = g.cell(i, j, k);
          if (share[c] <= 0) continue;
          const auto corners = cell_corners(g, i, j, k);
          double u[8][3], mean[3] = {0.0, 0.0, 0.0}, dx[3] = {0.0, 0.0, 0.0}, dy[3] = {0.0, 0.0, 0.0},
                          dz[3] = {0.0, 0.0, 0.0};
#pragma GCC unroll 8
          for (int corner = 0; corner < 8; ++corner)
#pragma GCC unroll 3
            for (int q = 0; q < 3; ++q) {
              const double v = u[corner][q] = state_.velocity[3 * corners[corner] + q];
              mean[q] += v;
              (corner & 1 ? dx[q] += v : dx[q] -= v);
              (corner & 2 ? dy[q] += v : dy[q] -= v);
              (corner & 4 ? dz[q] += v : dz[q] -= v);
            }
          // L times the corner offset (+-h/2, +-hy/2, +-h/2), by column: (h/2) (d/(4h)).
          double lx[3], ly[3], lz[3];
#pragma GCC unroll 3
          for (int q = 0; q < 3; ++q) {
            mean[q] /= 8.0;
            lx[q] = 0.5 * g.h * (dx[q] / (4.0 * g.h));
            ly[q] = 0.5 * g.hy * (dy[q] / (4.0 * g.hy));
            lz[q] = 0.5 * g.h * (dz[q] / (4.0 * g.h));
          }
#pragma GCC unroll 8
          for (int corner = 0; corner < 8; ++corner) {
            double* d = &delta[3 * corners[corner]];
#pragma GCC unroll 3
            for (int q = 0; q < 3; ++q) {
              const double linear = mean[q] + (corner & 1 ? lx[q] : -lx[q]) + (corner & 2 ? ly[q] : -ly[q]) +
                                    (corner & 4 ? lz[q] : -lz[q]);
              d[q] += share[c] * (u[corner][q] - linear);
            }
          }
        }
    // u -= alpha delta / m, the x and y components divided as a pair.
    for (size_t n = 0; n < g.nodes(); ++n) {
      const double m = mass[n];
      if (m <= mass_floor_ || constrained[n]) continue;
      double* u = &state_.velocity[3 * n];
      const double* d = &delta[3 * n];
      store_pair(u, load_pair(u) - alpha * load_pair(d) / m);
      u[2] -= alpha * d[2] / m;
    }
  }
}

void ContinuumSolver::apply_constraints() {
  boundaries_.constrain(state_);
  damp_hourglass();
  // Extend the velocity into empty nodes next to the material (two layers),
  // so the level set just outside the surface moves with it.
  const Grid& g = grid_;
  std::vector<char>& has = has_mass_;
  has.resize(g.nodes());
  for (size_t n = 0; n < g.nodes(); ++n) has[n] = state_.node_mass[n] > mass_floor_;
  for (int layer = 0; layer < 2; ++layer) {
    std::vector<char>& next = next_has_mass_;
    next = has;
    // Each node reads the nodes holding mass (has) and writes only itself, if it holds none.
    for_row_blocks(g.nz + 1, size_t(g.nx + 1) * g.ny, [&](int k_first, int k_end) {
    for (int k = k_first; k < k_end; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i <= g.nx; ++i) {
          const size_t n = g.node(i, j, k);
          if (has[n]) continue;
          Eigen::Vector3d sum = Eigen::Vector3d::Zero();
          int count = 0;
          auto take = [&](int ii, int jj, int kk) {
            if (ii < 0 || ii > g.nx || kk < 0 || kk > g.nz) return;
            const size_t m = g.node(ii, jj, kk);
            if (!has[m]) return;
            sum += Eigen::Vector3d(state_.velocity[3 * m], state_.velocity[3 * m + 1], state_.velocity[3 * m + 2]);
            ++count;
          };
          take(i - 1, j, k);
          take(i + 1, j, k);
          take(i, j, k - 1);
          take(i, j, k + 1);
          if (g.ny > 1) {
            take(i, j - 1, k);
            take(i, j + 1, k);
          }
          if (count == 0) continue;
          sum /= count;
          for (int q = 0; q < 3; ++q) state_.velocity[3 * n + q] = sum[q];
          next[n] = 1;
        }
    });
    has.swap(next);
  }
}

void ContinuumSolver::update_stress(bool frozen) {
  trial_stress(frozen);
  update_fluidity();
  plastic_update();
}

void ContinuumSolver::trial_stress(bool frozen) {
  const Grid& g = grid_;
  const double dt = state_.dt;
  mark_stress_cells();
  if (!frozen) {
    cell_velocities(g, state_.velocity, cell_velocity_, pool_);
    advect_upwind(g, cell_velocity_, dt, 6, state_.stress, &stress_cell_, stress_before_advection_, pool_);
  }
  rotated_.resize(g.cells());
  trial_.resize(g.cells());
  trial_rate_.resize(g.cells());
  trial_material_.resize(g.cells());
  if (nonlocal_) {
    g_loc_.resize(g.cells());
    inv_xi2_.resize(g.cells());
  }
  // The shear rate of L feeds only the rate-dependent local law (mu(I)).
  const bool rate_dependent = !nonlocal_ && scene_.yield.rate_dependent;
  // Cells are taken two at a time, one per lane of a DoublePair (a lone last
  // cell fills both lanes): each lane does its own cell's scalar arithmetic,
  // and the divider and the square root take both lanes at once. Three loops
  // over the pairs, so that each one's chain of dependent operations is short
  // enough for the processor to overlap the pairs: the velocity gradient with
  // its rotation Q and strain rate D (most divisions), the trial from them (the
  // products), and the local fluidity (square roots and divisions).
  auto rotations = [&](const CellAt& cell0, const CellAt& cell1, DoublePair Q[9], DoublePair D[6]) {
    double L0[9], L1[9];  // velocity_gradient takes the plane form on ny = 1
    velocity_gradient(g, state_.velocity, cell0.i, cell0.j, cell0.k, L0);
    velocity_gradient(g, state_.velocity, cell1.i, cell1.j, cell1.k, L1);
    DoublePair L[9];
    for (int q = 0; q < 9; ++q) L[q] = make_pair_of(L0[q], L1[q]);
    rotation_and_strain_rate_of(L, dt, Q, D);
    trial_rate_[cell0.c] = rate_dependent ? shear_rate(L0) : 0.0;
    trial_rate_[cell1.c] = rate_dependent ? shear_rate(L1) : 0.0;
  };
  auto elastic_trials = [&](size_t c0, size_t c1, const DoublePair Q[9], const DoublePair D[6]) {
    DoublePair old[6], rotated[6], trial[6];
    for (int q = 0; q < 6; ++q) old[q] = make_pair_of(state_.stress[6 * c0 + q], state_.stress[6 * c1 + q]);
    elastic_trial_of(old, Q, D, dt, moduli_, rotated, trial);
    for (int q = 0; q < 6; ++q) {
      rotated_[c0][q] = rotated[q][0];
      rotated_[c1][q] = rotated[q][1];
      trial_[c0][q] = trial[q][0];
      trial_[c1][q] = trial[q][1];
    }
    const DoublePair p = pressure_of(trial);
    trial_material_[c0] = p[0] > 0.0;
    trial_material_[c1] = p[1] > 0.0;
  };
  auto local_fluidities = [&](size_t c0, size_t c1) {
    DoublePair trial[6];
    for (int q = 0; q < 6; ++q) trial[q] = make_pair_of(trial_[c0][q], trial_[c1][q]);
    // mu_s is the yield law's mu_y(phi): the packing the particles feed back sets it.
    const DoublePair p = pressure_of(trial);
    const DoublePair mu_s = make_pair_of(yield_.mu_y(state_.phi[c0]), yield_.mu_y(state_.phi[c1]));
    const LocalFluidityOf<DoublePair> local =
        local_fluidity(scene_.nonlocal, shear_stress_of(trial) / p, mu_s, p, moduli_.shear, dt);
    g_loc_[c0] = local.g_loc[0];
    g_loc_[c1] = local.g_loc[1];
    inv_xi2_[c0] = local.inv_xi2[0];
    inv_xi2_[c1] = local.inv_xi2[1];
  };
  cell_list_.resize(g.cells());
  rotation_pairs_.resize(15 * (g.cells() / 2 + 1));
  for_cell_blocks([&](size_t first, size_t end) {
    // The block's cells carrying stress, with their (i, j, k), in its own slots
    // of cell_list_; pair t / 2 is (t, t + 1), or (t, t) for a lone last cell.
    CellAt* cells = &cell_list_[first];
    size_t count = 0;
    int i, j, k;
    g.cell_ijk(first, i, j, k);
    for (size_t c = first; c < end; ++c) {
      trial_material_[c] = 0;
      if (stress_cell_[c]) cells[count++] = {c, i, j, k};
      if (++i == g.nx) {
        i = 0;
        if (++j == g.ny) {
          j = 0;
          ++k;
        }
      }
    }
    auto second = [&](size_t t) { return t + 1 < count ? t + 1 : t; };
    DoublePair* QD = &rotation_pairs_[15 * (first / 2)];  // Q, D of pair t / 2 (the block's slots: first is even)
    for (size_t t = 0; t < count; t += 2)
      rotations(cells[t], cells[second(t)], &QD[15 * (t / 2)], &QD[15 * (t / 2) + 9]);
    for (size_t t = 0; t < count; t += 2)
      elastic_trials(cells[t].c, cells[second(t)].c, &QD[15 * (t / 2)], &QD[15 * (t / 2) + 9]);
    if (!nonlocal_) return;
    // The local fluidity of the cells with trial p > 0 (the fluidity's domain).
    count = 0;
    for (size_t c = first; c < end; ++c) {
      g_loc_[c] = 0.0;
      inv_xi2_[c] = 0.0;
      if (trial_material_[c]) cells[count++].c = c;
    }
    for (size_t t = 0; t < count; t += 2) local_fluidities(cells[t].c, cells[second(t)].c);
  });
}

void ContinuumSolver::update_fluidity() {
  if (!nonlocal_) return;
  fluidity_report_ = fluidity_solver_.solve(grid_, trial_material_, g_loc_, inv_xi2_, scene_.nonlocal.tolerance,
                                            scene_.nonlocal.max_iterations, state_.fluidity);
}

void ContinuumSolver::plastic_update() {
  const Grid& g = grid_;
  const double dt = state_.dt;
  const double damping_time = scene_.numerics.elastic_damping * g.h / wave_speed_, damping = damping_time / dt;
  for_cell_blocks([&](size_t first, size_t end) {
    for (size_t c = first; c < end; ++c) {
      double* stress = &state_.stress[6 * c];
      double* viscous = &state_.viscous_stress[6 * c];
      if (!stress_cell_[c]) {
        std::fill_n(stress, 6, 0.0);
        std::fill_n(viscous, 6, 0.0);
        continue;
      }
      SymTensor sigma = trial_[c];
      if (!nonlocal_) {
        yield_.return_to_yield(sigma, state_.phi[c], trial_rate_[c]);
      } else if (!trial_material_[c]) {
        sigma.fill(0.0);  // no tension
      } else {
        // Plastic shear rate g mu, implicit in tau: tau = tau_tr p / (p + G dt g), the deviator scaled.
        const double p = pressure(sigma), fluidity = std::max(state_.fluidity[c], 0.0);
        scale_deviator(sigma, p, p / (p + moduli_.shear * dt * fluidity));
      }
      if (dilatancy_ && pressure(sigma) > 0.0) {
        // Plastic volume change beta gamma_dot_p (dilatancy.hh), gamma_dot_p from the
        // shear part just done (g mu under the nonlocal rheology): p = p_tr + K dt beta gamma_dot_p.
        const double p = pressure(sigma);
        const double plastic_rate = std::max(shear_stress(trial_[c]) - shear_stress(sigma), 0.0) / (moduli_.shear * dt);
        const double dilated = dilated_pressure(scene_.dilatancy, p, state_.phi[c], plastic_rate, moduli_.bulk, dt);
        if (dilated > 0.0)
          for (int q = 0; q < 3; ++q) sigma[q] += p - dilated;
        else
          sigma.fill(0.0);  // compacted to no contact: no tension
      }
      for (int q = 0; q < 6; ++q) {
        stress[q] = sigma[q];
        viscous[q] = damping * (sigma[q] - rotated_[c][q]);
      }
    }
  });
}

void ContinuumSolver::transport() {
  const Grid& g = grid_;
  const double dt = state_.dt;
  fill_before_ = state_.fill;
  plate_before_ = solid_fraction_;
  // The surface and the plate move first (level_set_before_ gets the old level
  // set); phi then follows the solid volume.
  advect_upwind(g, cell_velocity_, dt, 1, state_.level_set, nullptr, level_set_before_, pool_);
  if ((state_.step + 1) % scene_.numerics.reinit_every == 0) reinitialize_level_set(g, state_.level_set);
  update_solid_fraction();
  recompute_fill();
  const PhiTransportInput input{level_set_before_, fill_before_, state_.fill, plate_before_, solid_fraction_, dt, kPhiMax,
                                [this](int i) { return boundaries_.face_open_fraction(state_, i); }};
  const PhiTransportResult moved = advect_phi(g, state_.velocity, input, state_.phi, phi_scratch_);
  state_.discharged_mass += kSolidDensity * moved.discharged;
  add_to(state_.phi_clamps, moved.clamps);
}

bool ContinuumSolver::solution_looks_sound() const {
  // x * 0 is (+-)0 for a finite x and NaN for an infinite or NaN one, which
  // compares unequal to 0: the lanes' "unequal" masks or-ed over a field.
  auto all_finite = [](const std::vector<double>& field) {
    const DoublePair zero = splat<DoublePair>(0.0);
    LaneMask unequal = {0, 0}, unequal_next = {0, 0};  // two masks: 4 values per round
    const size_t size = field.size(), quads = size / 4;
    const double* v = field.data();
    for (size_t n = 0; n < quads; ++n) {
      unequal |= load_pair(&v[4 * n]) * 0.0 != zero;
      unequal_next |= load_pair(&v[4 * n + 2]) * 0.0 != zero;
    }
    bool bad = any_lane(unequal | unequal_next);
    for (size_t n = 4 * quads; n < size; ++n) bad = bad || v[n] * 0.0 != 0.0;
    return !bad;
  };
  if (!all_finite(state_.velocity) || !all_finite(state_.stress) || !all_finite(state_.phi) ||
      !all_finite(state_.level_set))
    return false;
  // sqrt is monotone and correctly rounded: no node's speed exceeds the limit
  // when the square root of the largest |u|^2 does not.
  // The largest |u|^2 over even and over odd nodes, then of the two (the
  // largest of a set, whatever the order; the sums are the usual (ux^2 + uy^2) + uz^2).
  double speed2_even = 0, speed2_odd = 0;
  const double* velocity = state_.velocity.data();
  auto speed2 = [&](size_t n) {
    const double* u = &velocity[3 * n];
    const DoublePair xy = load_pair(u) * load_pair(u);
    return xy[0] + xy[1] + u[2] * u[2];
  };
  const size_t nodes = grid_.nodes();
  for (size_t n = 0; n + 1 < nodes; n += 2) {
    speed2_even = std::max(speed2_even, speed2(n));
    speed2_odd = std::max(speed2_odd, speed2(n + 1));
  }
  if (nodes % 2) speed2_even = std::max(speed2_even, speed2(nodes - 1));
  return !(std::sqrt(std::max(speed2_even, speed2_odd)) > scene_.numerics.max_speed_factor * wave_speed_);
}

void ContinuumSolver::check_solution() const {
  if (solution_looks_sound()) return;
  // Something is wrong: find the first offending node or cell and name it.
  const Grid& g = grid_;
  auto where = [&](const std::string& what) {
    std::ostringstream s;
    s << "step " << state_.step << ", t = " << state_.time << " tau (dt = " << state_.dt << "): " << what;
    return s.str();
  };
  const double limit = scene_.numerics.max_speed_factor * wave_speed_;
  for (size_t n = 0; n < g.nodes(); ++n) {
    const double* u = &state_.velocity[3 * n];
    if (!std::isfinite(u[0]) || !std::isfinite(u[1]) || !std::isfinite(u[2]))
      throw NumericalError(where("non-finite velocity at " + node_name(g, n)));
    const double speed = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    if (speed > limit) {
      std::ostringstream s;
      s << "unstable: speed " << speed << " exceeds " << scene_.numerics.max_speed_factor
        << " x the wave speed c_p = " << wave_speed_ << " at " << node_name(g, n) << " (dt = " << state_.dt
        << ", stable below about " << g.h / wave_speed_
        << " = h / c_p; or a boundary, e.g. the plate, moves faster than the material can follow)";
      // A pile too soft to carry its own weight elastically falls faster than its waves.
      const double load = kSolidDensity * scene_.material.phi * scene_.physics.gravity * scene_.material.fill_height;
      if (load > 0.1 * moduli_.bulk)
        s << "; the material is too soft for its load: rho g H / K = " << load / moduli_.bulk
          << " (material.bulk_modulus K = " << moduli_.bulk << ", rho g H = " << load
          << "), an elastic strain the model cannot carry: K must be well above rho g H";
      throw NumericalError(where(s.str()));
    }
  }
  for (size_t c = 0; c < g.cells(); ++c) {
    for (int q = 0; q < 6; ++q)
      if (!std::isfinite(state_.stress[6 * c + q])) throw NumericalError(where("non-finite stress at " + cell_name(g, c)));
    if (!std::isfinite(state_.phi[c]) || !std::isfinite(state_.level_set[c]))
      throw NumericalError(where("non-finite phi or level set at " + cell_name(g, c)));
  }
}

double ContinuumSolver::bulk_residual() const {
  const Grid& g = grid_;
  // The largest over each block of node rows (interior rows 1 .. nz - 1), then
  // over the blocks: a maximum, whatever the order.
  const size_t row_size = size_t(g.nx + 1) * g.ny, blocks_at_most = size_t(g.nz) + 1;
  std::vector<double>& worst_of_block = residual_scratch_;
  worst_of_block.assign(blocks_at_most, 0.0);
  const std::vector<char>& constrained = boundaries_.constrained_nodes(state_);  // before the threads read it
  for_row_blocks(g.nz, row_size, [&](int k_first, int k_end) {
  double worst = 0;  // written to its slot once (slots of two threads share a cache line)
  for (int k = std::max(k_first, 1); k < k_end; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 1; i < g.nx; ++i) {
        if (constrained[g.node(i, j, k)]) continue;
        bool bulk = true;
        for (int dk = -1; dk <= 0 && bulk; ++dk)
          for (int dj = -1; dj <= 0 && bulk; ++dj)
            for (int di = -1; di <= 0 && bulk; ++di) {
              const size_t c = g.cell(i + di, g.wrap_y(j + dj), k + dk);
              bulk = state_.fill[c] >= 1.0 && carries_stress(c);
            }
        if (!bulk) continue;
        const size_t n = g.node(i, j, k);
        const double weight = state_.node_mass[n] * scene_.physics.gravity;
        if (weight <= 0) continue;
        const double* f = &state_.force[3 * n];
        worst = std::max(worst, std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) / weight);
      }
  worst_of_block[size_t(k_first)] = worst;
  });
  return *std::max_element(worst_of_block.begin(), worst_of_block.end());
}

// ---------------------------------------------------------------- coupling

void ContinuumSolver::set_packing_fraction(const std::vector<double>& solid_fraction) {
  VERIFY(solid_fraction.size() == grid_.cells(), "one solid fraction per cell");
  const Grid& g = grid_;
  // The deposition kernel spreads the top layer of the pile into the empty
  // cells above the surface; that solid belongs to the material below, so in
  // each column it is folded down into the first cell holding material (as the
  // kernel folds weight back at the walls). Then phi, the packing of the
  // material part of a cell, is solid / fill.
  PhiClampTally clamped;
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      double carried = 0;
      for (int k = g.nz - 1; k >= 0; --k) {
        const size_t c = g.cell(i, j, k);
        const double solid = solid_fraction[c] + carried;
        if (state_.fill[c] <= kMinFillForPhi) {
          carried = solid;
          continue;
        }
        carried = 0;
        const double room = kPhiMax * state_.fill[c];
        if (solid > room) {
          clamped.feedback_capped += (solid - room) * g.cell_volume();
          ++clamped.capped_cells;
        }
        state_.phi[c] = std::min(kPhiMax, solid / state_.fill[c]);
      }
      // Solid carried below the lowest cell holding material: none in the column to take it.
      if (carried > 0) clamped.stranded += carried * g.cell_volume();
    }
  clamped.feedback_capped_largest = clamped.feedback_capped;
  add_to(state_.phi_clamps, clamped);
}

void ContinuumSolver::nudge_surface(const std::vector<double>& solid_fraction, double reference_phi, double weight) {
  VERIFY(solid_fraction.size() == grid_.cells() && reference_phi > 0 && weight >= 0 && weight <= 1,
         "nudge_surface arguments");
  // Target: the signed distance to the contour where the deposited solid
  // fraction is half the bulk value (a smoothed surface of the pile), built as
  // h (1/2 - solid / reference) (negative in the pile) and reinitialised.
  std::vector<double> target(grid_.cells());
  for (size_t c = 0; c < grid_.cells(); ++c) target[c] = grid_.h * (0.5 - solid_fraction[c] / reference_phi);
  reinitialize_level_set(grid_, target);
  for (size_t c = 0; c < grid_.cells(); ++c) state_.level_set[c] += weight * (target[c] - state_.level_set[c]);
  recompute_fill();
}

// ---------------------------------------------------------------- checkpoints

ContinuumSolverState ContinuumSolver::capture() const { return {state_, solid_fraction_, wave_speed_}; }

void ContinuumSolver::restore(const ContinuumSolverState& saved) {
  const ContinuumState& f = saved.fields;
  const size_t nodes = grid_.nodes(), cells = grid_.cells();
  auto check = [](const char* name, size_t got, size_t want) {
    if (got != want) {
      std::ostringstream s;
      s << "continuum array '" << name << "' holds " << got << " values, the scene's grid needs " << want;
      throw DataError(s.str());
    }
  };
  check("velocity", f.velocity.size(), 3 * nodes);
  check("node_mass", f.node_mass.size(), nodes);
  check("force", f.force.size(), 3 * nodes);
  check("stress", f.stress.size(), 6 * cells);
  check("viscous_stress", f.viscous_stress.size(), 6 * cells);
  check("phi", f.phi.size(), cells);
  check("level_set", f.level_set.size(), cells);
  check("fill", f.fill.size(), cells);
  check("fluidity", f.fluidity.size(), cells);
  check("plate_solid_fraction", saved.plate_solid_fraction.size(), cells);
  state_ = f;
  solid_fraction_ = saved.plate_solid_fraction;
  wave_speed_ = saved.wave_speed;
}

// ---------------------------------------------------------------- drivers

EquilibriumReport ContinuumSolver::relax_to_equilibrium() {
  // A pile whose weight would strain it elastically by more than 1/2 is outside
  // the small-strain model; with the outflow capped at the orifice it would not
  // blow up but creep on without meaning.
  const double load = kSolidDensity * scene_.material.phi * scene_.physics.gravity * scene_.material.fill_height;
  if (load > 0.5 * moduli_.bulk) {
    std::ostringstream s;
    s << "the material is too soft for its load: rho g H / K = " << load / moduli_.bulk
      << " (material.bulk_modulus K = " << moduli_.bulk << ", rho g H = " << load
      << "), an elastic strain the model cannot carry: K must be well above rho g H";
    throw NumericalError(s.str());
  }
  // A static pile before t = 0: orifice closed, plate at rest, material frozen.
  const bool was_open = state_.orifice_open;
  const double speed = state_.push_speed;
  state_.orifice_open = false;
  state_.push_speed = 0.0;
  dilatancy_ = false;
  update_time_step(false);  // the pseudo-time of the relaxation always takes the safe step
  EquilibriumDamping damping;  // adapted to the remaining motion (equilibrium_damping.hh)
  EquilibriumReport report;
  for (report.steps = 0; report.steps < scene_.numerics.relax_max_steps; ++report.steps) {
    update_velocity(true);
    report.residual = bulk_residual();
    if (report.residual < scene_.numerics.relax_tolerance && report.steps > 0) {
      report.converged = true;
      break;
    }
    damping.update(state_.force, state_.node_mass, state_.dt);
    for (double& u : state_.velocity) u *= 1.0 - damping.damping();
    apply_constraints();
    damping.remember(state_.velocity, state_.force);
    update_stress(true);
    check_solution();
  }
  std::fill(state_.velocity.begin(), state_.velocity.end(), 0.0);
  state_.orifice_open = was_open;
  state_.push_speed = speed;
  dilatancy_ = scene_.dilatancy.enabled;
  update_time_step(false);
  if (!report.converged) {
    std::ostringstream s;
    s << "initial equilibrium not reached: residual " << report.residual << " after " << report.steps
      << " steps (tolerance " << scene_.numerics.relax_tolerance << ", numerics.relax_max_steps)";
    throw NumericalError(s.str());
  }
  return report;
}

void ContinuumSolver::step(double until) {
  {
    ScopedPhase phase(timings_, phase_commands_);
    update_time_step();
    // Land on `until`: shorten the last step, or split the last two evenly so
    // no sliver of a step is left.
    const double remaining = until - state_.time;
    if (remaining <= state_.dt)
      state_.dt = remaining;
    else if (remaining < 2 * state_.dt)
      state_.dt = 0.5 * remaining;
    const double z = state_.plate_height + state_.push_speed * state_.dt;
    state_.plate_height = std::clamp(z, 0.0, scene_.push.z_max);
  }
  {
    ScopedPhase phase(timings_, phase_velocity_);
    update_velocity(false);
  }
  {
    ScopedPhase phase(timings_, phase_constraints_);
    apply_constraints();
  }
  {
    ScopedPhase phase(timings_, phase_stress_);
    trial_stress(false);
  }
  {
    ScopedPhase phase(timings_, phase_fluidity_);
    update_fluidity();
  }
  {
    ScopedPhase phase(timings_, phase_stress_);
    plastic_update();
  }
  {
    ScopedPhase phase(timings_, phase_transport_);
    transport();
  }
  state_.time += state_.dt;
  ++state_.step;
  {
    ScopedPhase phase(timings_, phase_checks_);
    check_solution();
  }
}

void ContinuumSolver::advance_to(double t) {
  const double tolerance = 1e-12 * std::max(1.0, std::abs(t));
  while (state_.time < t - tolerance) {
    step(t);
    if (t - state_.time <= tolerance) state_.time = t;
  }
}

}  // namespace granflow
