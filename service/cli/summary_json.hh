// RunSummary: the outcome of one `granflow run`, written as one JSON object by
// --summary-json (for scripts and benchmarks). Keys:
//   scene, status ("ok", or the error message), sim_time (tau), wall_seconds,
//   continuum_steps, dt (tau, the step size at the end), relax_steps,
//   relax_residual, relax_converged, frames (written to the session), out (the
//   session path or null), discharged_mass (m), phases {name: wall seconds}.
// A value that is not known (the run failed before it) is null.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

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
  std::optional<double> discharged_mass;  ///< mass out through the orifice, m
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
