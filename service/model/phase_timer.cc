#include "model/phase_timer.hh"

#include <numeric>

namespace granflow {

int PhaseTimings::phase(const std::string& name) {
  for (size_t i = 0; i < names_.size(); ++i)
    if (names_[i] == name) return static_cast<int>(i);
  names_.push_back(name);
  seconds_.push_back(0.0);
  return static_cast<int>(names_.size() - 1);
}

double PhaseTimings::total() const { return std::accumulate(seconds_.begin(), seconds_.end(), 0.0); }

}  // namespace granflow
