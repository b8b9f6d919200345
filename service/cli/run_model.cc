#include "cli/run_model.hh"

#include <cmath>

#include "model/coupled_model.hh"

namespace granflow {

RunModel::RunModel(const Scene& scene) : continuum_(std::make_unique<ContinuumSolver>(scene)) {}

RunModel::RunModel(const Scene& scene, Particles particles)
    : coupled_(std::make_unique<CoupledModel>(scene, std::move(particles))) {}

RunModel::~RunModel() = default;

EquilibriumReport RunModel::relax_to_equilibrium() {
  return coupled_ ? coupled_->relax_to_equilibrium() : continuum_->relax_to_equilibrium();
}

void RunModel::advance_to(double t) {
  if (coupled_) coupled_->advance_to(t);
  else continuum_->advance_to(t);
}

const ContinuumSolver& RunModel::continuum() const { return coupled_ ? coupled_->continuum() : *continuum_; }

const Particles* RunModel::particles() const { return coupled_ ? &coupled_->particles() : nullptr; }
long RunModel::particles_initial() const { return coupled_ ? long(coupled_->particles_initial()) : 0; }
long RunModel::particles_in() const { return coupled_ ? long(coupled_->particles().size()) : 0; }
long RunModel::discharged() const { return coupled_ ? coupled_->discharged() : 0; }
long RunModel::discrete_steps() const { return coupled_ ? coupled_->discrete_steps() : 0; }
double RunModel::max_overlap() const { return coupled_ ? coupled_->max_overlap() : 0.0; }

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

}  // namespace granflow
