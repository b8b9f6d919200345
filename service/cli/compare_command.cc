#include "cli/compare_command.hh"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "run/logging.hh"
#include "io/dem_comparison.hh"
#include "io/dem_reference.hh"
#include "io/quoted_string.hh"
#include "io/session_reader.hh"
#include "model/errors.hh"

namespace granflow {

namespace {

/// One compared window: its DEM and model fields and their metrics.
struct WindowResult {
  double t_start = 0, t_end = 0;  ///< the window (t_start, t_end], tau
  int frames = 0;                 ///< session frames averaged
  std::vector<DemCell> model;     ///< model fields on the reference cells
  FieldMetrics metrics;
};

/// The discharge-rate comparison.
struct RateResult {
  RateFit model, dem;
  double t_from = 0, t_to = 0;  ///< fit interval, tau
  double relative_error() const { return model.slope / dem.slope - 1; }
};

std::string json_number(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "null"; }

std::string json_metric(const Metric& m) {
  return fmt::format("{{\"value\": {}, \"cells\": {}}}", json_number(m.value), m.cells);
}

std::string json_metrics(const FieldMetrics& m) {
  return fmt::format(
      "{{\"velocity_material\": {}, \"velocity_flowing\": {}, \"phi\": {}, \"stress\": {}, \"stress_xx\": {}, "
      "\"stress_zz\": {}, \"stress_xz\": {}}}",
      json_metric(m.velocity_material), json_metric(m.velocity_flowing), json_metric(m.phi), json_metric(m.stress),
      json_metric(m.stress_xx), json_metric(m.stress_zz), json_metric(m.stress_xz));
}

std::string cell(const Metric& m, const char* fmtspec = "{:.4f}") {
  return std::isfinite(m.value) ? fmt::format(fmt::runtime(fmtspec), m.value) : std::string("-");
}

/// Writes `text` to the file `path`; OutputError naming `what` if it cannot.
void write_output(const std::string& path, const std::string& text, const char* what) {
  std::ofstream f(path);
  f << text;
  f.close();
  if (!f) throw OutputError(fmt::format("{}: cannot write {}", path, what));
}

std::string table_row(const std::string& label, int frames, const FieldMetrics& m) {
  return fmt::format("{:<12} {:>6} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}   {}/{}/{}/{}\n", label, frames,
                     cell(m.velocity_material), cell(m.velocity_flowing), cell(m.phi), cell(m.stress),
                     cell(m.stress_xx), cell(m.stress_zz), cell(m.stress_xz), m.velocity_material.cells,
                     m.velocity_flowing.cells, m.phi.cells, m.stress.cells);
}

}  // namespace

CLI::App* add_compare_command(CLI::App& app, CompareOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "compare", "Compare a session's fields and discharge with a DEM reference (definitions: docs/compare.md).");
  cmd->add_option("session", o.session, "Session file (HDF5, from granflow run --out)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--dem", o.dem, "DEM coarse-grained fields file (e.g. fields_W40_D6.txt)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--discharge", o.discharge, "DEM discharge file (t N_out N_in_box rate) for the rate error")
      ->check(CLI::ExistingFile);
  cmd->add_option("--against", o.against,
                  "Compare with this session's fields and discharge instead of the DEM's, on the DEM file's cells "
                  "and windows (e.g. the same scene at two grid spacings: does the field converge?)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--json", o.json, "Write the metrics as JSON to this file");
  cmd->add_option("--cells", o.cells,
                  "Write the overall (time-averaged) fields per reference cell, model beside reference, with each "
                  "cell's share of the flowing velocity error, as a text table to this file");
  cmd->add_option("--from", o.from, "Overall comparison: fields time-averaged over windows with t_start >= T, tau")
      ->capture_default_str();
  cmd->add_option("--until", o.until,
                  "Compare only the DEM windows that end at or before T, tau (default: every window of the DEM "
                  "file; the session must cover them)");
  cmd->add_option("--rate-from", o.rate_from, "Discharge rates: least-squares slopes over t >= T, tau")
      ->capture_default_str();
  cmd->add_option("--min-frames", o.min_frames, "Session frames required inside each compared window")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->footer(
      "Example (a 20 tau run against the 6 d reference; windows 0-2 .. 18-20):\n"
      "  granflow run config/silo_w40.toml --duration 20 --frame-every 0.1 --out w40.h5\n"
      "  granflow compare w40.h5 --dem config/reference/dem/fields_W40_D6.txt \\\n"
      "      --discharge config/reference/dem/discharge_W40_D6.txt --until 20 --json w40_compare.json\n"
      "Where the velocity error comes from (cells sorted by their share of it):\n"
      "  granflow compare w40.h5 --dem config/reference/dem/fields_W40_D6.txt --until 20 --cells w40_cells.txt\n"
      "  grep -v '^#' w40_cells.txt | sort -g -r -k20 | head\n"
      "The same run at h = 1.25 against the one at 0.833 (grid convergence), on the DEM's cells:\n"
      "  granflow compare w40_h125.h5 --against w40_h083.h5 --dem config/reference/dem/fields_W40_D6.txt --until 20");
  return cmd;
}

int compare_command(const CompareOptions& o) {
  auto log = logger("cli");
  const DemFields dem = read_dem_fields(o.dem);
  std::optional<DemDischarge> dem_discharge;
  if (!o.discharge.empty()) dem_discharge = read_dem_discharge(o.discharge);
  const SessionReader session(o.session);
  const GridMapping mapping = map_geometry(session.grid(), dem);
  const std::vector<double>& time = session.time();
  const double t_last = time.empty() ? 0.0 : time.back();
  // The reference: the DEM's fields, or another session's on the same cells (--against).
  std::optional<SessionReader> other;
  std::optional<GridMapping> other_mapping;
  if (!o.against.empty()) {
    other.emplace(o.against);
    try {
      other_mapping = map_geometry(other->grid(), dem);
    } catch (const DataError& e) {
      throw DataError(fmt::format("{} (--against): {}", o.against, e.what()));
    }
  }
  const std::string reference_name = other ? o.against : o.dem;
  if (other && dem_discharge)
    log->warn("--discharge {} is not used: with --against the reference rate is {}'s", o.discharge, o.against);

  // The windows compared: all of the DEM file's, or those ending by --until.
  std::vector<const DemWindow*> selected;
  for (const DemWindow& w : dem.windows)
    if (!o.until || w.t_start + dem.window_length <= *o.until + 1e-9) selected.push_back(&w);
  if (selected.empty())
    throw UsageError(fmt::format("--until {} selects no DEM window (the first is ({}, {}])", *o.until,
                                 dem.windows.front().t_start, dem.windows.front().t_start + dem.window_length));
  // One session's fields of window w on the reference cells, and its frame count.
  const auto window_fields = [&](const SessionReader& s, const std::string& path, const GridMapping& m,
                                 const DemWindow& w) {
    const double t_end = w.t_start + dem.window_length;
    // A frame's recorded time may pass its nominal time by less than one step.
    const double tol = s.max_step() + 1e-9;
    const double last = s.time().empty() ? 0.0 : s.time().back();
    if (t_end > last + tol)
      throw DataError(fmt::format(
          "{}: the session ends at t = {} tau but DEM window ({}, {}] is to be compared ({} windows in {}, the last "
          "ending at {}); run longer or limit the windows with --until",
          path, last, w.t_start, t_end, dem.windows.size(), o.dem, dem.windows.back().t_start + dem.window_length));
    WindowAverage avg(m);
    for (size_t f = 0; f < s.time().size(); ++f)
      if (s.time()[f] > w.t_start + tol && s.time()[f] <= t_end + tol) avg.add(s.frame(f));
    if (avg.frames() < o.min_frames)
      throw DataError(fmt::format("{}: window ({}, {}] has {} session frames, fewer than the {} required "
                                  "(record with a smaller --frame-every, e.g. 0.1)",
                                  path, w.t_start, t_end, avg.frames(), o.min_frames));
    return std::make_pair(avg.frames(), avg.mean());
  };

  std::vector<WindowResult> results;
  std::vector<std::vector<DemCell>> references;  // per compared window
  for (const DemWindow* w : selected) {
    WindowResult r;
    r.t_start = w->t_start;
    r.t_end = w->t_start + dem.window_length;
    std::tie(r.frames, r.model) = window_fields(session, o.session, mapping, *w);
    references.push_back(other ? window_fields(*other, o.against, *other_mapping, *w).second : w->cells);
    r.metrics = compare_fields(r.model, references.back(), dem.nx, dem.nz);
    results.push_back(std::move(r));
  }

  // Overall: the fields time-averaged over the windows from --from.
  std::vector<std::vector<DemCell>> model_steady, reference_steady;
  std::vector<double> steady_starts;
  int steady_frames = 0;
  for (size_t i = 0; i < results.size(); ++i)
    if (results[i].t_start >= o.from - 1e-9) {
      model_steady.push_back(results[i].model);
      reference_steady.push_back(references[i]);
      steady_starts.push_back(results[i].t_start);
      steady_frames += results[i].frames;
    }
  if (steady_starts.empty())
    throw UsageError(fmt::format("--from {}: no compared window starts at or after it (the last starts at {})",
                                 o.from, results.back().t_start));
  const std::vector<DemCell> model_overall = time_average(model_steady);
  const std::vector<DemCell> reference_overall = time_average(reference_steady);
  const FieldMetrics overall = compare_fields(model_overall, reference_overall, dem.nx, dem.nz);

  // Discharge rates over the same interval for both: [rate_from, end of the session (and of the DEM)].
  // The reference's cumulative count (times, counts): the other session's, or the DEM's; null: none.
  const std::vector<double>* reference_time = nullptr;
  const std::vector<double>* reference_count = nullptr;
  if (other && !other->discharged().empty()) {
    reference_time = &other->time();
    reference_count = &other->discharged();
  } else if (!other && dem_discharge) {
    reference_time = &dem_discharge->time;
    reference_count = &dem_discharge->n_out;
  }
  std::optional<RateResult> rate;
  if (reference_count && !session.discharged().empty()) {
    RateResult r;
    r.t_from = o.rate_from;
    r.t_to = std::min(t_last, reference_time->back());
    r.model = least_squares_slope(time, session.discharged(), r.t_from, r.t_to);
    r.dem = least_squares_slope(*reference_time, *reference_count, r.t_from, r.t_to);
    if (r.model.points >= 2 && r.dem.points >= 2) rate = r;
    else log->warn("discharge: fewer than 2 points in t = {} .. {} tau; no rate comparison", r.t_from, r.t_to);
  } else if (reference_count || other) {  // one side counts no particles
    log->warn("no /frames/discharged in {} (a continuum-alone run); no rate comparison",
              session.discharged().empty() ? o.session : o.against);
  }

  // Table.
  std::string out = fmt::format("granflow compare: {} against {}{}\n", o.session, reference_name,
                                other ? fmt::format(" (on the cells and windows of {})", o.dem) : "");
  if (rate)
    out += fmt::format("discharge rate (least-squares, t = {:g} .. {:g} tau): model {:.2f}/tau, {} {:.2f}/tau, "
                       "relative error {:+.3f}\n",
                       rate->t_from, rate->t_to, rate->model.slope, other ? "reference" : "DEM", rate->dem.slope,
                       rate->relative_error());
  else
    out += other ? std::string("discharge rate: not compared (needs two coupled sessions)\n")
                 : std::string("discharge rate: not compared (needs --discharge and a coupled session)\n");
  out += fmt::format("{:<12} {:>6} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}   cells v_mat/v_flow/phi/stress\n",
                     "window", "frames", "v_mat", "v_flow", "phi", "stress", "s_xx", "s_zz", "s_xz");
  for (const WindowResult& r : results)
    out += table_row(fmt::format("{:g}-{:g}", r.t_start, r.t_end), r.frames, r.metrics);
  out += table_row(fmt::format("avg {:g}-{:g}", steady_starts.front(), steady_starts.back() + dem.window_length),
                   steady_frames, overall);
  std::fputs(out.c_str(), stdout);

  if (!o.json.empty()) {
    std::string j = "{\n";
    j += fmt::format("  \"session\": {},\n  \"dem\": {},\n  \"discharge_file\": {},\n  \"against\": {},\n",
                     quoted_string(o.session), quoted_string(o.dem),
                     o.discharge.empty() ? "null" : quoted_string(o.discharge),
                     other ? quoted_string(o.against) : "null");
    j += fmt::format(
        "  \"grid\": {{\"model_h\": {}, \"reference_cell\": {}, \"model_cells_per_reference_cell\": {}, "
        "\"reference_cells_per_model_cell\": {}, \"ny\": {}}},\n",
        json_number(session.grid().h), json_number(dem.cell), mapping.model_per_ref, mapping.ref_per_model,
        mapping.model_ny);
    if (rate)
      j += fmt::format(
          "  \"discharge\": {{\"t_from\": {}, \"t_to\": {}, \"model_rate\": {}, \"dem_rate\": {}, "
          "\"relative_error\": {}, \"model_points\": {}, \"dem_points\": {}}},\n",
          json_number(rate->t_from), json_number(rate->t_to), json_number(rate->model.slope),
          json_number(rate->dem.slope), json_number(rate->relative_error()), rate->model.points, rate->dem.points);
    else
      j += "  \"discharge\": null,\n";
    j += "  \"windows\": [\n";
    for (size_t i = 0; i < results.size(); ++i)
      j += fmt::format("    {{\"t_start\": {}, \"t_end\": {}, \"frames\": {}, \"metrics\": {}}}{}\n",
                       json_number(results[i].t_start), json_number(results[i].t_end), results[i].frames,
                       json_metrics(results[i].metrics), i + 1 < results.size() ? "," : "");
    j += "  ],\n";
    std::string starts;
    for (double t : steady_starts) starts += (starts.empty() ? "" : ", ") + json_number(t);
    j += fmt::format("  \"overall\": {{\"from\": {}, \"window_starts\": [{}], \"frames\": {}, \"metrics\": {}}}\n}}\n",
                     json_number(o.from), starts, steady_frames, json_metrics(overall));
    write_output(o.json, j, "the JSON");
  }
  if (!o.cells.empty())
    write_output(o.cells, cell_table(model_overall, reference_overall, dem.nx, dem.nz, dem.cell), "the cell table");
  return 0;
}

}  // namespace granflow
