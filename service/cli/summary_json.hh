// RunSummary: the outcome of one `granflow run`, written as one JSON object by
// --summary-json (for scripts and benchmarks). Keys:
//   scene, status ("ok", or the error message), sim_time (tau), wall_seconds,
//   continuum_steps, dt (tau, the step size at the end), relax_steps,
//   relax_residual, relax_converged, frames (written to the session), out (the
//   session path or null), snapshots (particle snapshots written),
//   discharged_mass (m), phi_mean (mean phi of the cells full of material);
//   coupled runs: particles_initial, particles_final, discharged (counts),
//   discrete_steps, max_overlap (d; the particles after the last discrete step);
//   clamps {phi_capped, phi_feedback_capped, phi_feedback_capped_largest,
//   phi_floored, phi_stranded (solid volume, d^3),
//   phi_capped_cells, particles_pushed_inside, particle_push_largest (d)}:
//   what the model's bounds changed since t = 0 (model/clamp_tally.hh);
//   phases {name: wall seconds} (continuum phases, then advect, relax, deposit).
// A value that is not known (the run failed before it, or a continuum-alone
// run has no particles) is null.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "model/clamp_tally.hh"

namespace granflow {

struct RunSummary {
  std::string scene;            ///< scene name
  std::string status = "ok";    ///< "ok" or the error message
  double sim_time = 0;          ///< sim time reached, tau
  double wall_seconds = 0;      ///< wall time of the whole run (relaxation included), s
  long continuum_steps = 0;     ///< continuum steps since t = 0
  std::optional<double> dt;     ///< last continuum step size, tau
  std::optional<long> relax_steps;       ///< steps of the initial relaxation
  std::optional<double> relax_residual;  ///< its final bulk residual
  std::optional<bool> relax_converged;   ///< whether it reached the tolerance
  long frames = 0;                       ///< frames written to the session file
  std::optional<std::string> out;        ///< session file, if any
  long snapshots = 0;                    ///< particle snapshots written to the session file
  std::optional<double> discharged_mass;  ///< mass out through the orifice, m
  std::optional<double> phi_mean;         ///< mean phi over cells with fill >= 1 at the end
  std::optional<long> particles_initial;  ///< coupled: particles at t = 0
  std::optional<long> particles_final;    ///< coupled: particles in the container at the end
  std::optional<long> discharged;         ///< coupled: particles out through the orifice
  std::optional<long> discrete_steps;     ///< coupled: discrete steps since t = 0
  std::optional<double> max_overlap;      ///< coupled: largest overlap of the particles after the last discrete step, d
  std::optional<ClampTally> clamps;       ///< what the bounds changed since t = 0
  std::vector<std::pair<std::string, double>> phases;  ///< wall seconds per step phase
};

/// `s` as a JSON string literal (quoted; ", \ and control characters escaped).
std::string json_string(std::string_view s);

/// A number as JSON: shortest round-trip text; null if not finite.
std::string json_number(double v);

/// The summary as one JSON object (pretty-printed, ending in a newline).
std::string summary_to_json(const RunSummary& summary);

/// Writes summary_to_json() to `path`; throws OutputError if it cannot.
void write_summary_json(const std::string& path, const RunSummary& summary);

}  // namespace granflow
