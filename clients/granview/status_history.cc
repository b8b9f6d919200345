#include "granview/status_history.hh"

#include "granctl/json_object.hh"

namespace granflow::granview {

using granctl::json_number;

void StatusHistory::add(const StatusPoint& point) {
  std::lock_guard lock(mutex_);
  points_.push_back(point);
  while (!points_.empty() && points_.front().wall_seconds < point.wall_seconds - window_) points_.pop_front();
  while (points_.size() > 20000) points_.pop_front();  // bound memory even at a very high status rate
}

std::string StatusHistory::json(const std::string& unit) const {
  std::string points = "[";
  {
    std::lock_guard lock(mutex_);
    for (std::size_t n = 0; n < points_.size(); ++n) {
      const StatusPoint& p = points_[n];
      points += (n ? ",[" : "[") + json_number(p.wall_seconds) + "," + json_number(p.sim_time) + "," +
                json_number(p.discharge_rate) + "," + json_number(p.real_time_factor) + "]";
    }
  }
  points += "]";
  granctl::JsonObject j;
  j.add("unit", unit).add("window_s", window_).add_raw("points", points);
  return j.str();
}

}  // namespace granflow::granview
