// StatusHistory: the last minutes of one unit's Status (discharge rate and
// real-time factor against wall time), so a page opened late still draws
// its time plot from the start of the window. Thread-safe.
#pragma once

#include <deque>
#include <mutex>
#include <string>

namespace granflow::granview {

struct StatusPoint {
  double wall_seconds = 0;      ///< s: Unix time the bridge received the Status
  double sim_time = 0;          ///< tau
  double discharge_rate = 0;    ///< particles per tau
  double real_time_factor = 0;  ///< sim seconds per wall second
};

class StatusHistory {
 public:
  /// Keeps points received in the last `window_seconds`.
  explicit StatusHistory(double window_seconds = 300) : window_(window_seconds) {}

  void add(const StatusPoint& point);
  /// {"unit": ..., "window_s": ..., "points": [[wall_s, sim_time, discharge_rate, rtf], ...]}
  std::string json(const std::string& unit) const;

 private:
  double window_;
  mutable std::mutex mutex_;
  std::deque<StatusPoint> points_;
};

}  // namespace granflow::granview
