#include "granreplay/session_info.hh"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include <fmt/format.h>

#include "io/scene_file.hh"

namespace granflow::granreplay {

namespace {

/// BoundaryCommand kinds by value (granflow::CommandKind), as granctl types them.
std::string command_kind_name(int32_t kind) {
  switch (kind) {
    case granflow::ORIFICE_OPEN: return "orifice open";
    case granflow::ORIFICE_CLOSE: return "orifice close";
    case granflow::SET_PUSH_SPEED: return "push";
    case granflow::PAUSE: return "pause";
    case granflow::RESUME: return "resume";
    case granflow::RESET: return "reset";
  }
  return fmt::format("kind {}", kind);
}

std::string command_text(const RecordedCommand& c) {
  std::string what = command_kind_name(c.kind);
  if (c.kind == granflow::SET_PUSH_SPEED) what += fmt::format(" --speed {:g}", c.push_speed);
  if (c.kind == granflow::ORIFICE_OPEN && c.orifice_width > 0) what += fmt::format(" --width {:g}", c.orifice_width);
  return what;
}

std::string clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}

/// At most this many commands are listed one by one (the rest are counted).
constexpr size_t kCommandsListed = 20;

}  // namespace

std::string session_info(const Recording& r, double seconds_per_tau) {
  std::string out;
  const auto line = [&](const std::string& key, const std::string& value) {
    out += fmt::format("{:<16}{}\n", key, value);
  };
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(r.path(), ec);
  line("file", ec ? r.path() : fmt::format("{} ({:.3g} MB)", r.path(), bytes / 1e6));
  std::string layout = fmt::format("granflow-session v{}", r.format_version());
  if (!r.writer().empty()) layout += ", written by " + r.writer();
  if (r.part()) layout += fmt::format(", part {}", *r.part());
  if (!r.previous().empty()) layout += fmt::format(" (after {})", r.previous());
  line("layout", layout);
  line("unit", r.unit().empty() ? "(none recorded: replays as 'silo')" : r.unit());
  if (r.bead_diameter()) line("bead diameter", fmt::format("{:g} m", *r.bead_diameter()));

  // The scene, as far as it loads (a newer writer's keys may not).
  if (r.scene_toml().empty()) {
    line("scene", "(no /scene/toml)");
  } else {
    try {
      const Scene s = parse_scene(r.scene_toml(), r.path() + ":/scene/toml");
      line("scene", fmt::format("'{}': container {:g} x {:g} x {:g} d, filled to {:g} d at phi {:g}", s.name,
                                s.container.width, s.container.depth, s.container.height, s.material.fill_height,
                                s.material.phi));
      line("orifice", fmt::format("{} at t = 0, width {:g} d at x = {:g} d", s.orifice.open ? "open" : "closed",
                                  s.orifice.width, s.orifice.center));
      if (s.push.x_max > s.push.x_min)
        line("plate", fmt::format("x {:g} .. {:g} d, speed {:g} sqrt(g d) at t = 0, up to {:g} d", s.push.x_min,
                                  s.push.x_max, s.push.speed, s.push.z_max));
      line("particles", s.discrete.enabled ? (s.discrete.recycle ? "coupled, recycled" : "coupled")
                                           : "none (continuum alone)");
    } catch (const std::exception& e) {
      line("scene", fmt::format("(does not load here: {})", e.what()));
    }
  }
  const RecordedGrid& g = r.grid();
  line("grid", fmt::format("{} x {} x {} cells, h = {:g} d, hy = {:g} d", g.nx, g.ny, g.nz, g.h, g.hy));

  // Frames and duration.
  const size_t n = r.frames();
  if (n == 0) {
    line("frames", "none");
  } else {
    const double t0 = r.time().front(), t1 = r.time().back();
    line("frames", fmt::format("{} (steps {} .. {}), t = {:.6g} .. {:.6g} tau", n, r.step().front(), r.step().back(),
                               t0, t1));
    if (n > 1) line("frame interval", fmt::format("{:.4g} tau (mean)", (t1 - t0) / (n - 1)));
    if (r.wall_time().size() >= n)
      line("duration", fmt::format("{:.6g} tau of sim time in {:.4g} s ({}) of wall time", t1 - t0,
                                   r.wall_time()[n - 1] - r.wall_time()[0],
                                   clock_text(r.wall_time()[n - 1] - r.wall_time()[0])));
    else
      line("duration", fmt::format("{:.6g} tau of sim time; no wall times: replays in {:.4g} s at {:.4g} s per tau",
                                   t1 - t0, (t1 - t0) * seconds_per_tau, seconds_per_tau));
    if (!r.discharged().empty())
      line("discharged", fmt::format("{} .. {} particles out{}", r.discharged().front(), r.discharged().back(),
                                     r.particles_in().empty() ? ""
                                                              : fmt::format(", {} .. {} in the container",
                                                                            r.particles_in().front(),
                                                                            r.particles_in().back())));
    // The fields are readable at both ends (a damaged file fails here).
    granflow::FieldFrame frame;
    r.read_frame(0, frame, "check");
    r.read_frame(n - 1, frame, "check");
  }

  // Commands.
  if (!r.has_command_table()) {
    line("commands", "(no /commands: a granflow run file records none)");
  } else {
    const auto& cs = r.commands();
    const size_t accepted = std::count_if(cs.begin(), cs.end(), [](const RecordedCommand& c) { return c.accepted; });
    line("commands", fmt::format("{} received, {} accepted, {} rejected", cs.size(), accepted, cs.size() - accepted));
    for (size_t i = 0; i < cs.size() && i < kCommandsListed; ++i) {
      const RecordedCommand& c = cs[i];
      out += fmt::format("  {:>9.3f} s  t = {:<9.5g} {:<26} {} seq {}: {}\n", c.wall_time, c.sim_time,
                         command_text(c), c.source, c.seq,
                         c.accepted ? "accepted" : "rejected (" + c.reason + ")");
    }
    if (cs.size() > kCommandsListed) out += fmt::format("  ... and {} more\n", cs.size() - kCommandsListed);
  }

  // Status summary.
  const auto& ss = r.status();
  if (ss.empty()) {
    line("status", "(no /status recorded)");
  } else {
    std::map<std::string, size_t> health;
    double rtf_sum = 0, rtf_min = INFINITY, rtf_max = -INFINITY;
    size_t rtf_n = 0;
    for (const RecordedStatus& s : ss) {
      ++health[s.health.empty() ? "(empty)" : s.health];
      if (s.health == "ok" || s.health == "lagging") {  // while stepping: paused and idle intervals are 0 by design
        rtf_sum += s.real_time_factor;
        rtf_min = std::min(rtf_min, s.real_time_factor);
        rtf_max = std::max(rtf_max, s.real_time_factor);
        ++rtf_n;
      }
    }
    std::string counts;
    for (const auto& [name, count] : health) counts += fmt::format("{}{} {}", counts.empty() ? "" : ", ", name, count);
    line("status", fmt::format("{} samples, t = {:.6g} .. {:.6g} tau: {}", ss.size(), ss.front().sim_time,
                               ss.back().sim_time, counts));
    if (rtf_n)
      line("real-time", fmt::format("factor {:.3g} mean, {:.3g} .. {:.3g} while running ({} samples); requested {}",
                                    rtf_sum / rtf_n, rtf_min, rtf_max, rtf_n,
                                    ss.back().requested_pace == 0 ? std::string("max")
                                                                  : fmt::format("{:.3g}", ss.back().requested_pace)));
    const RecordedStatus& last = ss.back();
    line("last status", fmt::format("{} continuum / {} discrete steps, {} particles in, {} discharged, {} frames "
                                    "published ({} skipped)",
                                    last.continuum_steps, last.discrete_steps, last.particles, last.discharged,
                                    last.field_frames, last.field_frames_skipped));
    for (auto it = ss.rbegin(); it != ss.rend(); ++it)
      if (it->health == "failed") {
        line("failure", fmt::format("at t = {:.6g} tau: {}", it->sim_time, it->health_message));
        break;
      }
  }
  if (!r.state().empty()) {
    const RecordedState& s = r.state().back();
    line("last state", fmt::format("orifice {} (width {:g} d), push speed {:g}, plate {:g} d{}",
                                   s.orifice_open ? "open" : "closed", s.orifice_width, s.push_speed, s.plate_height,
                                   s.paused ? ", paused" : ""));
  }
  return out;
}

}  // namespace granflow::granreplay
