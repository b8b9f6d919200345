#include "run/run_model.hh"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "run/logging.hh"
#include "io/packing_cache.hh"
#include "model/coupled_model.hh"
#include "model/errors.hh"

namespace granflow {

RunModel::RunModel(const Scene& scene) : continuum_(std::make_unique<ContinuumSolver>(scene)) {}

RunModel::RunModel(const Scene& scene, Particles particles)
    : coupled_(std::make_unique<CoupledModel>(scene, std::move(particles))) {}

RunModel::~RunModel() = default;

EquilibriumReport RunModel::relax_to_equilibrium() {
  return coupled_ ? coupled_->relax_to_equilibrium() : continuum_->relax_to_equilibrium();
}

void RunModel::advance_to(double t, const std::function<void()>& after_step) {
  if (!after_step) {
    if (coupled_) coupled_->advance_to(t);
    else continuum_->advance_to(t);
    return;
  }
  // The loops of CoupledModel::advance_to and ContinuumSolver::advance_to,
  // step by step (the same steps: each is step(t) on the same state).
  const double tolerance = 1e-12 * std::max(1.0, std::abs(t));
  if (coupled_) {
    while (coupled_->time() < t - tolerance) {
      coupled_->step(t);
      after_step();
    }
    return;
  }
  while (continuum_->time() < t - tolerance) {
    continuum_->step(t);
    if (t - continuum_->time() <= tolerance) continuum_->state().time = t;
    after_step();
  }
}

ModelState RunModel::capture() const {
  if (coupled_) return coupled_->capture();
  return ModelState{.continuum = continuum_->capture(), .discrete = std::nullopt};
}

void RunModel::restore(const ModelState& state) {
  if (coupled_) {
    coupled_->restore(state);
    return;
  }
  if (state.discrete)
    throw DataError("the state holds particles (a coupled run), the scene runs the continuum alone");
  continuum_->restore(state.continuum);
}

void RunModel::step() {
  if (coupled_) coupled_->step();
  else continuum_->step();
}

ContinuumSolver& RunModel::solver() { return coupled_ ? coupled_->continuum() : *continuum_; }

void RunModel::set_threads(int threads) {
  if (coupled_) {
    coupled_->set_threads(threads);
    return;
  }
  if (threads < 1) throw ConfigError("the thread count must be at least 1");
  continuum_->set_pool(nullptr);
  pool_ = threads > 1 ? std::make_unique<WorkerPool>(threads) : nullptr;
  continuum_->set_pool(pool_.get());
}

void RunModel::set_orifice_open(bool open) { solver().set_orifice_open(open); }
void RunModel::set_orifice_width(double width) { solver().set_orifice_width(width); }
void RunModel::set_push_speed(double speed) { solver().set_push_speed(speed); }

const ContinuumSolver& RunModel::continuum() const { return coupled_ ? coupled_->continuum() : *continuum_; }

const Particles* RunModel::particles() const { return coupled_ ? &coupled_->particles() : nullptr; }
long RunModel::particles_initial() const { return coupled_ ? long(coupled_->particles_initial()) : 0; }
long RunModel::particles_in() const { return coupled_ ? long(coupled_->particles().size()) : 0; }
long RunModel::discharged() const { return coupled_ ? coupled_->discharged() : 0; }
long RunModel::discrete_steps() const { return coupled_ ? coupled_->discrete_steps() : 0; }
double RunModel::max_overlap() const { return coupled_ ? coupled_->max_overlap() : 0.0; }
ClampTally RunModel::clamps() const {
  return coupled_ ? coupled_->clamps() : ClampTally{continuum().state().phi_clamps, {}};
}

std::vector<std::pair<std::string, double>> RunModel::phases() const {
  std::vector<std::pair<std::string, double>> out;
  const auto add = [&out](const PhaseTimings& t) {
    for (size_t i = 0; i < t.names().size(); ++i) out.emplace_back(t.names()[i], t.seconds()[i]);
  };
  add(continuum().timings());
  if (coupled_) add(coupled_->discrete_timings());
  return out;
}

double RunModel::phi_mean() const {
  const std::vector<double>& phi = continuum().phi();
  const std::vector<double>& fill = continuum().fill();
  double sum = 0;
  long count = 0;
  for (size_t c = 0; c < phi.size(); ++c)
    if (fill[c] >= 1.0) sum += phi[c], ++count;
  return count > 0 ? sum / count : NAN;
}

FrameView RunModel::frame(std::vector<double>& velocity) const {
  const ContinuumSolver& s = continuum();
  velocity = s.cell_velocity();
  frame_phi_ = s.phi();
  frame_stress_ = s.stress();
  const std::vector<double>& fill = s.fill();
  const std::vector<double>& solid = s.plate_solid_fraction();
  for (size_t c = 0; c < fill.size(); ++c) {
    if (fill[c] > 0.0 && solid[c] < 1.0) continue;
    frame_phi_[c] = 0.0;
    velocity[3 * c] = velocity[3 * c + 1] = velocity[3 * c + 2] = 0.0;
    if (solid[c] >= 1.0) std::fill_n(frame_stress_.begin() + 6 * c, 6, 0.0);
  }
  return {.time = s.time(),
          .step = s.steps(),
          .phi = frame_phi_,
          .velocity = velocity,
          .stress = frame_stress_,
          .surface = s.level_set(),
          .solid = solid,
          .discharged = discharged(),
          .particles_in = particles_in()};
}

std::unique_ptr<RunModel> restore_run_model(const Scene& scene, const ModelState& state) {
  if (scene.discrete.enabled != state.discrete.has_value())
    throw DataError(scene.discrete.enabled ? "the scene is coupled (discrete.enabled) but the state has no particles"
                                           : "the scene runs the continuum alone but the state holds particles");
  auto model = scene.discrete.enabled ? std::make_unique<RunModel>(scene, state.discrete->particles)
                                      : std::make_unique<RunModel>(scene);
  model->restore(state);
  return model;
}

std::unique_ptr<RunModel> make_run_model(const Scene& scene) {
  if (!scene.discrete.enabled) {
    logger("model")->info("continuum alone (discrete.enabled = false)");
    return std::make_unique<RunModel>(scene);
  }
  auto io = logger("io");
  if (scene.packing.source != "generate") {
    io->info("packing: reading {}", scene.packing.source);
  } else {
    const std::string dir = scene.packing.cache ? default_packing_cache_dir() : "";
    const std::string entry = dir.empty() ? "" : packing_cache_file(packing_request(scene), dir);
    if (!entry.empty() && std::filesystem::exists(entry))
      io->info("packing: seed {} from the cache {}", scene.packing.seed, entry);
    else
      io->info("packing: generating seed {} (not cached{}): this may take a few seconds (~10 s for 80k particles)",
               scene.packing.seed, dir.empty() ? "" : ", will be stored in " + dir);
  }
  const auto start = std::chrono::steady_clock::now();
  Particles particles = initial_packing(scene, default_packing_cache_dir());
  io->info("packing: {} particles in {:.3g} s", particles.size(),
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  return std::make_unique<RunModel>(scene, std::move(particles));
}

}  // namespace granflow
