#include "model/continuum/equilibrium_damping.hh"

#include <algorithm>
#include <cmath>

#include "model/verify.hh"

namespace granflow {

void EquilibriumDamping::update(const std::vector<double>& force, const std::vector<double>& mass, double dt) {
  if (velocity_.empty()) return;
  VERIFY(velocity_.size() == 3 * mass.size() && force.size() == velocity_.size() && force_.size() == velocity_.size(),
         "equilibrium damping: 3 values per node");
  double stiffness = 0, inertia = 0;  // v . K v dt and v . M v
  for (size_t n = 0; n < mass.size(); ++n) {
    if (mass[n] <= 0) continue;
    for (int q = 0; q < 3; ++q) {
      const double v = velocity_[3 * n + q];
      stiffness -= v * (force[3 * n + q] - force_[3 * n + q]);
      inertia += mass[n] * v * v;
    }
  }
  if (!(inertia > 0) || !(stiffness > 0)) return;  // also NaN
  const double omega = std::sqrt(stiffness / (dt * inertia));
  damping_ = std::clamp(omega * dt, 1e-4, 0.5);
}

void EquilibriumDamping::remember(const std::vector<double>& velocity, const std::vector<double>& force) {
  velocity_ = velocity;
  force_ = force;
}

}  // namespace granflow
