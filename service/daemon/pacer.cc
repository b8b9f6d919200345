#include "daemon/pacer.hh"

#include <limits>

namespace granflow {

Pacer::Pacer(double factor, double seconds_per_tau)
    : factor_(factor), tau_per_second_(factor > 0 ? factor / seconds_per_tau : 0) {}

void Pacer::restart(double sim_time, Clock::time_point now) {
  start_sim_ = sim_time;
  start_wall_ = now;
}

double Pacer::target(Clock::time_point now) const {
  if (unpaced()) return std::numeric_limits<double>::infinity();
  return start_sim_ + tau_per_second_ * std::chrono::duration<double>(now - start_wall_).count();
}

Pacer::Clock::time_point Pacer::when(double sim_time) const {
  if (unpaced()) return start_wall_;
  const std::chrono::duration<double> offset((sim_time - start_sim_) / tau_per_second_);
  return start_wall_ + std::chrono::duration_cast<Clock::duration>(offset);
}

double Pacer::backlog_seconds(double sim_time, Clock::time_point now) const {
  if (unpaced()) return 0;
  return (target(now) - sim_time) / tau_per_second_;
}

}  // namespace granflow
