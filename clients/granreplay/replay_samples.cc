#include "granreplay/replay_samples.hh"

#include <algorithm>

#include <fmt/format.h>

#include "io/scene_file.hh"

namespace granflow::granreplay {

namespace {

/// Sim time (tau) over which a made-up Status measures the discharge rate and pace.
constexpr double kRateWindow = 1.0;

}  // namespace

granflow::Status replay_status(const RecordedStatus& r, const ReplayInfo& info) {
  granflow::Status s;
  s.unit(info.unit);
  s.sim_time(r.sim_time);
  s.wall_time(info.wall_seconds);
  const double shown = info.paused ? 0.0 : info.rate;  // paused: nothing goes by
  s.real_time_factor(r.real_time_factor * shown);
  s.tau_per_wall_second(r.tau_per_wall_second * shown);
  s.requested_pace(r.requested_pace * info.rate);
  s.continuum_steps(r.continuum_steps);
  s.discrete_steps(r.discrete_steps);
  s.particles(r.particles);
  s.discharged(r.discharged);
  s.discharge_rate(r.discharge_rate);
  s.health("replay");
  std::string message = fmt::format("replay of {}{}", info.file, info.paused ? ", paused" : "");
  if (info.rate != 1) message += fmt::format(" at rate {:g}", info.rate);
  if (!r.health.empty())
    message += fmt::format(" (recorded: {}{})", r.health, r.health_message.empty() ? "" : ": " + r.health_message);
  s.health_message(message);
  s.field_frames(r.field_frames);
  s.field_frames_skipped(r.field_frames_skipped);
  s.recording("off");  // a replay records nothing
  s.recorded_frames(0);
  s.recorded_frames_dropped(0);
  return s;
}

RecordedStatus status_from_frame(const Recording& rec, const Playlist& playlist, size_t index,
                                 double seconds_per_tau) {
  RecordedStatus s;
  const auto& t = rec.time();
  s.sim_time = t[index];
  s.wall_time = playlist.frame_at()[index];
  s.continuum_steps = static_cast<uint64_t>(std::max<int64_t>(0, rec.step()[index]));
  if (!rec.particles_in().empty()) s.particles = static_cast<uint64_t>(std::max<int64_t>(0, rec.particles_in()[index]));
  if (!rec.discharged().empty()) s.discharged = static_cast<uint64_t>(std::max<int64_t>(0, rec.discharged()[index]));
  // Rates over the frames of the last kRateWindow tau (none before the first frame played).
  size_t from = index;
  while (from > playlist.first_frame() && t[index] - t[from - 1] <= kRateWindow + 1e-9) --from;
  const double sim = t[index] - t[from];
  const double wall = playlist.frame_at()[index] - playlist.frame_at()[from];
  if (sim > 0 && !rec.discharged().empty()) s.discharge_rate = (rec.discharged()[index] - rec.discharged()[from]) / sim;
  if (sim > 0 && wall > 0) {
    s.tau_per_wall_second = sim / wall;
    s.real_time_factor = sim * seconds_per_tau / wall;
  }
  s.requested_pace = 0;  // unknown: what the recorder was asked for is not in a v1 file
  s.field_frames = index + 1;
  return s;
}

granflow::BoundaryState replay_state(const RecordedState& r, const std::string& unit) {
  granflow::BoundaryState s;
  s.unit(unit);
  s.sim_time(r.sim_time);
  s.orifice_open(r.orifice_open);
  s.orifice_width(r.orifice_width);
  s.push_speed(r.push_speed);
  s.plate_height(r.plate_height);
  s.has_plate(r.has_plate);
  s.paused(r.paused);
  s.last_accepted_source(r.last_accepted_source);
  s.last_accepted_seq(r.last_accepted_seq);
  s.last_rejected_source(r.last_rejected_source);
  s.last_rejected_seq(r.last_rejected_seq);
  s.last_rejected_reason(r.last_rejected_reason);
  return s;
}

std::optional<RecordedState> state_from_scene(const Recording& rec, size_t index) {
  if (rec.scene_toml().empty()) return std::nullopt;
  Scene scene;
  try {
    scene = parse_scene(rec.scene_toml(), rec.path() + ":/scene/toml");
  } catch (const std::exception&) {
    return std::nullopt;
  }
  RecordedState s;
  s.sim_time = rec.time()[index];
  s.orifice_open = scene.orifice.open;
  s.orifice_width = scene.orifice.width;
  s.has_plate = scene.push.x_max > scene.push.x_min;
  s.push_speed = s.has_plate ? scene.push.speed : 0.0;
  // The plate starts at the base and integrates its speed, bounded to [0, z_max] (docs/model.md).
  s.plate_height = s.has_plate ? std::clamp(scene.push.speed * s.sim_time, 0.0, scene.push.z_max) : 0.0;
  return s;
}

}  // namespace granflow::granreplay
