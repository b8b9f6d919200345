#include "cli/summary_json.hh"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

#include "io/quoted_string.hh"
#include "model/errors.hh"

namespace granflow {

std::string json_string(std::string_view s) { return quoted_string(s); }

std::string json_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

namespace {

template <class T>
std::string json_optional(const std::optional<T>& v) {
  if (!v) return "null";
  if constexpr (std::is_same_v<T, double>) return json_number(*v);
  else if constexpr (std::is_same_v<T, bool>) return *v ? "true" : "false";
  else if constexpr (std::is_same_v<T, std::string>) return json_string(*v);
  else return fmt::format("{}", *v);
}

}  // namespace

std::string summary_to_json(const RunSummary& s) {
  std::string phases;
  for (const auto& [name, seconds] : s.phases)
    phases += fmt::format("{}\n    {}: {}", phases.empty() ? "" : ",", json_string(name), json_number(seconds));
  phases = phases.empty() ? "{}" : "{" + phases + "\n  }";

  std::string out = "{\n";
  const auto field = [&](std::string_view key, const std::string& value) {
    out += fmt::format("{}  {}: {}", out.size() > 2 ? ",\n" : "", json_string(key), value);
  };
  field("scene", json_string(s.scene));
  field("status", json_string(s.status));
  field("sim_time", json_number(s.sim_time));
  field("wall_seconds", json_number(s.wall_seconds));
  field("continuum_steps", fmt::format("{}", s.continuum_steps));
  field("dt", json_optional(s.dt));
  field("relax_steps", json_optional(s.relax_steps));
  field("relax_residual", json_optional(s.relax_residual));
  field("relax_converged", json_optional(s.relax_converged));
  field("frames", fmt::format("{}", s.frames));
  field("out", json_optional(s.out));
  field("snapshots", fmt::format("{}", s.snapshots));
  field("discharged_mass", json_optional(s.discharged_mass));
  field("phi_mean", json_optional(s.phi_mean));
  field("particles_initial", json_optional(s.particles_initial));
  field("particles_final", json_optional(s.particles_final));
  field("discharged", json_optional(s.discharged));
  field("discrete_steps", json_optional(s.discrete_steps));
  field("max_overlap", json_optional(s.max_overlap));
  if (s.clamps) {
    const ClampTally& c = *s.clamps;
    field("clamps", fmt::format("{{\"phi_capped\": {}, \"phi_feedback_capped\": {}, "
                                "\"phi_feedback_capped_largest\": {}, \"phi_floored\": {}, \"phi_stranded\": {}, "
                                "\"phi_capped_cells\": {}, \"particles_pushed_inside\": {}, "
                                "\"particle_push_largest\": {}}}",
                                json_number(c.phi.capped), json_number(c.phi.feedback_capped),
                                json_number(c.phi.feedback_capped_largest), json_number(c.phi.floored),
                                json_number(c.phi.stranded), c.phi.capped_cells, c.particles.pushed_inside,
                                json_number(c.particles.largest_push)));
  } else {
    field("clamps", "null");
  }
  field("phases", phases);
  return out + "\n}\n";
}

void write_summary_json(const std::string& path, const RunSummary& summary) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  if (!f) throw OutputError(fmt::format("{}: cannot write the summary: {}", path, std::strerror(errno)));
  f << summary_to_json(summary);
  f.close();
  if (!f) throw OutputError(fmt::format("{}: cannot write the summary", path));
}

}  // namespace granflow
