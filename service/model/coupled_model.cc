#include "model/coupled_model.hh"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/discrete/cell_strain.hh"
#include "model/discrete/coarse_graining.hh"
#include "model/discrete/free_fall.hh"
#include "model/errors.hh"

namespace granflow {

namespace {

/// splitmix64: a small portable PRNG (same sequence everywhere), uniform in [0, 1).
double next_uniform(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return double(z >> 11) * 0x1.0p-53;
}

/// The largest particle diameter, at least 1 d (the unit), d.
double largest_diameter(const Particles& p) {
  double largest = 1.0;
  for (double d : p.diameter) largest = std::max(largest, d);
  return largest;
}

/// Mean deposited solid fraction of the bulk cells (those above 0.4), the
/// reference for the half-density surface contour; 0.6 when there are none.
double bulk_solid_fraction(const std::vector<double>& solid) {
  double sum = 0;
  long count = 0;
  for (double s : solid)
    if (s > 0.4) sum += s, ++count;
  return count > 0 ? sum / count : 0.6;
}

}  // namespace

CoupledModel::CoupledModel(const Scene& scene, Particles particles)
    : scene_(scene),
      discrete_(scene.discrete),
      continuum_(scene),
      particles_(std::move(particles)),
      relaxation_(walls()),  // continuum_ and scene_ are built before relaxation_
      landing_(scene.container.width, scene.container.depth, largest_diameter(particles_)),
      recycle_state_(std::uint64_t(scene.discrete.recycle_seed)) {
  if (!(discrete_.relaxation > 0 && discrete_.relaxation <= 1)) throw ConfigError("discrete.relaxation must be in (0, 1]");
  if (discrete_.sweeps < 0) throw ConfigError("discrete.sweeps must be >= 0");
  phase_advect_ = timings_.phase("advect");
  phase_relax_ = timings_.phase("relax");
  phase_deposit_ = timings_.phase("deposit");
  const Grid& g = continuum_.grid();
  displacement_.assign(3 * g.nodes(), 0.0);
  unrelaxed_strain_.assign(g.cells(), 0.0);
  initial_count_ = particles_.size();
  fall_speed_.assign(particles_.size(), 0.0);
  diameter_max_ = largest_diameter(particles_);
  for (std::int64_t id : particles_.id) next_id_ = std::max(next_id_, id + 1);
}

WallGeometry CoupledModel::walls() const {
  const ContinuumState& s = continuum_.state();
  WallGeometry w;
  w.width = continuum_.grid().width();
  w.depth = scene_.container.depth;
  w.orifice_open = s.orifice_open;
  w.slot_x0 = scene_.orifice.center - 0.5 * s.orifice_width;
  w.slot_x1 = scene_.orifice.center + 0.5 * s.orifice_width;
  w.plate_present = scene_.push.x_max > scene_.push.x_min && s.plate_height > 0;
  w.plate_x_min = scene_.push.x_min;
  w.plate_x_max = scene_.push.x_max;
  w.plate_z = s.plate_height;
  return w;
}

EquilibriumReport CoupledModel::relax_to_equilibrium() {
  deposit(1.0);  // phi from the packing and the level set on the pile surface
  return continuum_.relax_to_equilibrium();
}

void CoupledModel::step(double until) {
  continuum_.step(until);
  const ContinuumState& s = continuum_.state();
  const Grid& g = continuum_.grid();
  const double dt = s.dt;
  for (size_t n = 0; n < g.nodes(); ++n) {
    double* d = &displacement_[3 * n];
    const double* u = &s.velocity[3 * n];
    d[0] += u[0] * dt, d[1] += u[1] * dt, d[2] += u[2] * dt;
    if (s.node_mass[n] > 0)
      max_node_displacement_ = std::max(max_node_displacement_, std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
  }
  ++steps_since_discrete_;
  bool due;
  if (discrete_.fixed_interval > 0)
    due = steps_since_discrete_ >= discrete_.fixed_interval;
  else
    due = max_node_displacement_ >= discrete_.max_displacement ||
          continuum_.time() - time_of_discrete_ >= discrete_.max_interval ||
          (discrete_.max_strain_overlap > 0 &&
           max_cell_strain(g, displacement_, s.fill) * diameter_max_ >= discrete_.max_strain_overlap);
  if (due) discrete_step();
}

void CoupledModel::set_threads(int threads) {
  if (threads < 1) throw ConfigError("the thread count must be at least 1");
  pool_ = threads > 1 ? std::make_unique<WorkerPool>(threads) : nullptr;
  relaxation_.set_pool(pool_.get());
  continuum_.set_pool(pool_.get());
}

void CoupledModel::advance_to(double t) {
  const double tolerance = 1e-12 * std::max(1.0, std::abs(t));
  while (continuum_.time() < t - tolerance) step(t);
}

void CoupledModel::discrete_step() {
  {
    ScopedPhase phase(timings_, phase_advect_);
    advect();
  }
  {
    ScopedPhase phase(timings_, phase_relax_);
    relaxation_.set_walls(walls());
    const RelaxationParams params{discrete_.relaxation, discrete_.sweeps, 0.0, /*measure_after=*/false};
    if (discrete_.skip_rest) relaxation_.relax(particles_, params, active_);
    else relaxation_.relax(particles_, params);
    max_overlap_known_ = false;
  }
  {
    ScopedPhase phase(timings_, phase_deposit_);
    // After the relaxation, which can push a particle over the slot below the base.
    remove_discharged();
    deposit(discrete_.surface_nudge);
  }
  std::fill(displacement_.begin(), displacement_.end(), 0.0);
  max_node_displacement_ = 0;
  steps_since_discrete_ = 0;
  time_of_discrete_ = continuum_.time();
  ++discrete_steps_;
}

void CoupledModel::choose_relaxed() {
  const Grid& g = continuum_.grid();
  const size_t n = particles_.size();
  active_.assign(n, 1);
  last_active_ = n;
  if (!discrete_.skip_rest) return;
  // Strain accumulated since each cell was last relaxed; the strained cells and
  // those around them are relaxed now, and start again from zero.
  cell_strain(g, displacement_, strain_);
  for (size_t c = 0; c < g.cells(); ++c) unrelaxed_strain_[c] += strain_[c];
  relaxed_cells(g, unrelaxed_strain_, discrete_.relax_strain_overlap / diameter_max_, relax_cell_);
  for (size_t c = 0; c < g.cells(); ++c)
    if (relax_cell_[c]) unrelaxed_strain_[c] = 0;
  last_active_ = particles_in_cells(g, particles_, relax_cell_, active_, pool_.get());
}

void CoupledModel::advect() {
  const Grid& g = continuum_.grid();
  const WallGeometry w = walls();
  WorkerPool* pool = pool_.get();
  interpolate_nodes(g, displacement_, particles_, moved_, pool);
  choose_relaxed();
  const size_t n = particles_.size();
  const double interval = continuum_.time() - time_of_discrete_;
  const double rest_distance = discrete_.rest_speed * interval;
  // Particles above the material (free_fall.hh) are not carried: they fall
  // after the carried ones have moved, onto where those are now.
  const std::vector<double>& surface = continuum_.level_set();
  carried_.resize(n);
  for_ranges(pool, n, kAdvectBlock, [&](size_t first, size_t end) {
    for (size_t p = first; p < end; ++p)
      carried_[p] = !(fall_speed_[p] > 0 ||
                      interpolate_cells(g, surface, particles_.x[p], particles_.y[p], particles_.z[p]) > kDetachedHeight);
  });
  falling_.clear();
  for (size_t p = 0; p < n; ++p)
    if (!carried_[p]) falling_.push_back(p);
  // The carried ones move on the pool, each its own; their corrections are kept
  // per block and counted in particle order, as one loop would count them.
  block_pushes_.resize((n + kAdvectBlock - 1) / kAdvectBlock);
  for_ranges(pool, n, kAdvectBlock, [&](size_t first, size_t end) {
    std::vector<double>& pushes = block_pushes_[first / kAdvectBlock];
    pushes.clear();
    for (size_t p = first; p < end; ++p) {
      if (!carried_[p]) continue;
      const double dx = moved_.x[p], dy = moved_.y[p], dz = moved_.z[p];
      // Not relaxed and at rest: left where it is.
      if (!active_[p] && std::sqrt(dx * dx + dy * dy + dz * dz) < rest_distance) continue;
      const Placement placed = move_inside(p, particles_.x[p] + dx, particles_.y[p] + dy, particles_.z[p] + dz, w);
      if (placed.push > 0) pushes.push_back(placed.push);
    }
  });
  for (const std::vector<double>& pushes : block_pushes_)
    for (double push : pushes) count_push(push);
  if (falling_.empty()) return;
  landing_.build(particles_, carried_);
  for (size_t p : falling_) {
    const double x = particles_.x[p], y = particles_.y[p], z = particles_.z[p];
    const double landing_z = landing_.landing_height(particles_, x, y, z, particles_.diameter[p]);
    const FallResult fall = fall_through_interval(z, fall_speed_[p], interval, scene_.physics.gravity, landing_z);
    fall_speed_[p] = fall.speed;
    const Placement placed = move_inside(p, x, y, fall.z, w);
    count_push(placed.push);
    if (placed.z_stopped) fall_speed_[p] = 0;  // stopped by the base or the plate: landed there
    if (!active_[p]) active_[p] = 1, ++last_active_;  // relaxed against what it meets
  }
}

CoupledModel::Placement CoupledModel::move_inside(size_t p, double x, double y, double z, const WallGeometry& w) {
  const double r = 0.5 * particles_.diameter[p];
  const double x_free = x, z_free = z;
  x = std::clamp(x, r, w.width - r);  // stopped at the side walls
  y = std::fmod(y, w.depth);
  if (y < 0) y += w.depth;
  const bool over_slot = w.orifice_open && x > w.slot_x0 && x < w.slot_x1;
  const bool over_plate = w.plate_present && x >= w.plate_x_min && x <= w.plate_x_max;
  if (over_plate)
    z = std::max(z, w.plate_z + r);  // particles stay above the plate
  else if (!over_slot)
    z = std::max(z, r);  // stopped at the closed base
  particles_.x[p] = x, particles_.y[p] = y, particles_.z[p] = z;
  return {std::abs(x - x_free) + std::abs(z - z_free), z != z_free};
}

void CoupledModel::count_push(double push) {
  if (!(push > 0)) return;
  ++particle_clamps_.pushed_inside;
  particle_clamps_.total_push += push;
  particle_clamps_.largest_push = std::max(particle_clamps_.largest_push, push);
}

void CoupledModel::remove_discharged() {
  long removed = 0;
  for (size_t p = 0; p < particles_.size();) {
    if (particles_.z[p] >= 0) {
      ++p;
      continue;
    }
    ++removed;
    if (discrete_.recycle) {
      recycle(p);
      active_[p] = 1;
      fall_speed_[p] = 0;
      ++p;
    } else {
      particles_.remove(p);
      active_[p] = active_.back();
      active_.pop_back();
      fall_speed_[p] = fall_speed_.back();
      fall_speed_.pop_back();
    }
  }
  if (removed > 0) {
    discharged_ += removed;
    discharge_record_.emplace_back(continuum_.time(), discharged_);
  }
}

void CoupledModel::recycle(size_t n) {
  const WallGeometry w = walls();
  const double d = particles_.diameter[n], r = 0.5 * d;
  // Random spots on the pile: the first where the particle touches no other
  // (not even one left above the material), else the one of the least
  // overlap; the relaxation separates what is left.
  constexpr int kTries = 8;
  double best[3] = {0, 0, 0}, best_overlap = std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt < kTries && best_overlap > 0; ++attempt) {
    const double x = r + next_uniform(recycle_state_) * (w.width - d);
    const double y = next_uniform(recycle_state_) * w.depth;
    const double z = std::min(landing_height(n, x, y) + 1e-3, scene_.container.height - r);
    const double overlap = largest_overlap(n, x, y, z);
    if (overlap < best_overlap) best[0] = x, best[1] = y, best[2] = z, best_overlap = overlap;
  }
  particles_.x[n] = best[0], particles_.y[n] = best[1], particles_.z[n] = best[2];
  particles_.id[n] = next_id_++;
}

double CoupledModel::landing_height(size_t n, double x, double y) const {
  const double d = particles_.diameter[n], depth = walls().depth;
  // The continuum's free surface above (x, y): the zero of the level set in the
  // highest cell of the column inside the material (the base if none is).
  const Grid& g = continuum_.grid();
  const int i = std::clamp(int(x / g.h), 0, g.nx - 1), j = std::clamp(int(y / g.hy), 0, g.ny - 1);
  double surface = 0;
  for (int k = g.nz - 1; k >= 0; --k) {
    const double phi = continuum_.level_set()[g.cell(i, j, k)];
    if (phi < 0) {
      surface = g.cell_z(k) - phi;
      break;
    }
  }
  // Lowest height at (x, y) touching no particle of the pile: above every one
  // whose horizontal distance (periodic in y) is under the contact distance,
  // ignoring particles more than a diameter above the surface (left behind
  // above the material, they would otherwise stack recycled particles into a
  // column that grows out of the container).
  double z = 0.5 * d;
  for (size_t p = 0; p < particles_.size(); ++p) {
    if (p == n || particles_.z[p] > surface + 1.0) continue;
    double ry = std::abs(particles_.y[p] - y);
    ry = std::min(ry, depth - ry);
    const double rx = particles_.x[p] - x, contact = 0.5 * (particles_.diameter[p] + d);
    const double rho2 = rx * rx + ry * ry;
    if (rho2 < contact * contact) z = std::max(z, particles_.z[p] + std::sqrt(contact * contact - rho2));
  }
  return z;
}

double CoupledModel::largest_overlap(size_t n, double x, double y, double z) const {
  const double d = particles_.diameter[n], depth = walls().depth;
  double largest = 0;
  for (size_t p = 0; p < particles_.size(); ++p) {
    if (p == n) continue;
    double ry = std::abs(particles_.y[p] - y);
    ry = std::min(ry, depth - ry);
    const double rx = particles_.x[p] - x, rz = particles_.z[p] - z, contact = 0.5 * (particles_.diameter[p] + d);
    const double dist2 = rx * rx + ry * ry + rz * rz;
    if (dist2 < contact * contact) largest = std::max(largest, contact - std::sqrt(dist2));
  }
  return largest;
}

double CoupledModel::max_overlap() const {
  if (!max_overlap_known_) {
    // The particles as the last discrete step left them, counted as its
    // relaxation counts (a particle it did not relax only against one it did).
    max_overlap_ = discrete_.skip_rest ? relaxation_.measure(particles_, active_).max_overlap
                                       : relaxation_.measure(particles_).max_overlap;
    max_overlap_known_ = true;
  }
  return max_overlap_;
}

ModelState CoupledModel::capture() const {
  ModelState m;
  m.continuum = continuum_.capture();
  DiscreteState& d = m.discrete.emplace();
  d.particles = particles_;
  d.fall_speed = fall_speed_;
  d.displacement = displacement_;
  d.unrelaxed_strain = unrelaxed_strain_;
  d.steps_since_discrete = steps_since_discrete_;
  d.time_of_discrete = time_of_discrete_;
  d.max_node_displacement = max_node_displacement_;
  d.discrete_steps = discrete_steps_;
  d.initial_count = std::int64_t(initial_count_);
  d.discharged = discharged_;
  d.discharge_record = discharge_record_;
  d.max_overlap = max_overlap();
  d.last_active = std::int64_t(last_active_);
  d.recycle_state = recycle_state_;
  d.next_id = next_id_;
  d.particle_clamps = particle_clamps_;
  return m;
}

void CoupledModel::restore(const ModelState& m) {
  if (!m.discrete) throw DataError("the state has no discrete phase (a continuum-alone run), the scene is coupled");
  const DiscreteState& d = *m.discrete;
  const Grid& g = continuum_.grid();
  if (d.displacement.size() != 3 * g.nodes() || d.unrelaxed_strain.size() != g.cells())
    throw DataError("discrete arrays 'displacement' / 'unrelaxed_strain' do not match the scene's grid");
  const Particles& p = d.particles;
  const size_t n = p.size();
  if (p.y.size() != n || p.z.size() != n || p.diameter.size() != n || p.id.size() != n || d.fall_speed.size() != n)
    throw DataError("particle arrays of different lengths");
  if (d.initial_count < 0 || d.last_active < 0 || d.discharged < 0 || d.discrete_steps < 0)
    throw DataError("negative discrete counter");
  continuum_.restore(m.continuum);
  particles_ = p;
  fall_speed_ = d.fall_speed;
  displacement_ = d.displacement;
  unrelaxed_strain_ = d.unrelaxed_strain;
  active_.clear();
  steps_since_discrete_ = d.steps_since_discrete;
  time_of_discrete_ = d.time_of_discrete;
  max_node_displacement_ = d.max_node_displacement;
  discrete_steps_ = d.discrete_steps;
  initial_count_ = size_t(d.initial_count);
  discharged_ = d.discharged;
  discharge_record_ = d.discharge_record;
  max_overlap_ = d.max_overlap;
  max_overlap_known_ = true;
  last_active_ = size_t(d.last_active);
  recycle_state_ = d.recycle_state;
  next_id_ = d.next_id;
  particle_clamps_ = d.particle_clamps;
  relaxation_.set_walls(walls());
}

void CoupledModel::deposit(double nudge) {
  deposit_volume_fraction(continuum_.grid(), particles_, solid_, pool_.get());
  const Grid& g = continuum_.grid();
  // Density, yield and the surface nudge all see the coarse-grained deposit:
  // on fine grids the raw one is rough at the cell scale, and a surface
  // drawn through it has slopes steeper than repose that creep for ever.
  coarse_grain_along_x(g, coarse_graining_passes(discrete_.phi_smoothing, g.h), solid_);
  if (nudge > 0) continuum_.nudge_surface(solid_, bulk_solid_fraction(solid_), nudge);
  continuum_.set_packing_fraction(solid_);
}

}  // namespace granflow
