// Pacer: where the model's sim time should be at a wall-clock instant, for a
// requested real-time factor (0 = as fast as possible). A backlog too large
// to catch up (the model cannot keep the pace) is dropped rather than run
// off later in a burst; the daemon reports it as "lagging".
#pragma once

#include <chrono>

namespace granflow {

class Pacer {
 public:
  using Clock = std::chrono::steady_clock;

  /// `factor` sim seconds per wall second (0 = max); `seconds_per_tau` maps
  /// tau to sim seconds.
  Pacer(double factor, double seconds_per_tau);

  bool unpaced() const { return factor_ == 0; }
  double tau_per_wall_second() const { return tau_per_second_; }  ///< 0 when unpaced

  /// From `now` on, sim time `sim_time` (tau) is on schedule.
  void restart(double sim_time, Clock::time_point now);
  /// The sim time (tau) the model should have reached at `now`.
  double target(Clock::time_point now) const;
  /// The wall instant at which target() reaches `sim_time`.
  Clock::time_point when(double sim_time) const;
  /// Wall seconds the model at `sim_time` is behind schedule at `now` (<= 0: on time).
  double backlog_seconds(double sim_time, Clock::time_point now) const;

 private:
  double factor_;
  double tau_per_second_;
  double start_sim_ = 0;
  Clock::time_point start_wall_{};
};

}  // namespace granflow
