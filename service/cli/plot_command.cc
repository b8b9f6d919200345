#include "cli/plot_command.hh"

#include <cmath>
#include <cstdio>
#include <tuple>
#include <vector>

#include <fmt/format.h>

#include "run/logging.hh"
#include "cli/plot_fields.hh"
#include "cli/plot_render.hh"
#include "io/dem_reference.hh"
#include "io/session_reader.hh"
#include "model/errors.hh"

namespace granflow {

namespace {

/// "WxH" -> (W, H); UsageError unless both are integers in [200, 8000].
std::pair<int, int> parse_size(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X') || w < 200 ||
      h < 200 || w > 8000 || h > 8000)
    throw UsageError(fmt::format("--size {}: expected WxH in px, each 200 .. 8000 (e.g. 800x600)", text));
  return {w, h};
}

/// The frame to draw: --frame, else the one nearest --time, else the last.
size_t select_frame(const PlotOptions& o, const SessionReader& session) {
  const std::vector<double>& time = session.time();
  if (time.empty()) throw DataError(fmt::format("{}: the session has no frames", o.session));
  if (o.frame) {
    if (*o.frame < 0 || size_t(*o.frame) >= time.size())
      throw DataError(fmt::format("--frame {}: out of range: {} has {} frames (0 .. {}, t = {:g} .. {:g} tau)",
                                  *o.frame, o.session, time.size(), time.size() - 1, time.front(), time.back()));
    return size_t(*o.frame);
  }
  if (!o.time) return time.size() - 1;
  const double tol = session.max_step() + 1e-9;
  if (!(*o.time >= time.front() - tol && *o.time <= time.back() + tol))
    throw DataError(fmt::format("--time {}: out of range: {} has frames from t = {:g} to {:g} tau", *o.time,
                                o.session, time.front(), time.back()));
  size_t best = 0;
  for (size_t f = 1; f < time.size(); ++f)
    if (std::abs(time[f] - *o.time) < std::abs(time[best] - *o.time)) best = f;
  return best;
}

/// Mean of the frames' fields (each value over the frames).
SessionFrame mean_frame(const SessionReader& session, const std::vector<size_t>& frames) {
  SessionFrame sum = session.frame(frames.front());
  for (size_t i = 1; i < frames.size(); ++i) {
    const SessionFrame f = session.frame(frames[i]);
    auto add = [](std::vector<float>& a, const std::vector<float>& b) {
      for (size_t q = 0; q < a.size(); ++q) a[q] += b[q];
    };
    add(sum.phi, f.phi), add(sum.velocity, f.velocity), add(sum.stress, f.stress), add(sum.surface, f.surface);
    add(sum.solid, f.solid);
  }
  const float w = 1.0f / float(frames.size());
  for (auto* a : {&sum.phi, &sum.velocity, &sum.stress, &sum.surface, &sum.solid})
    for (float& v : *a) v *= w;
  return sum;
}

}  // namespace

CLI::App* add_plot_command(CLI::App& app, PlotOptions& o) {
  CLI::App* cmd = app.add_subcommand(
      "plot", "Draw a session frame's field on the x-z slice (y-averaged) as a PNG, optionally beside the DEM's.");
  cmd->add_option("session", o.session, "Session file (HDF5, from granflow run --out)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--field", o.field, "phi, speed, pressure, shear_rate or principal_stress")->required();
  auto* time = cmd->add_option("--time", o.time, "Draw the frame nearest this sim time, tau");
  auto* frame = cmd->add_option("--frame", o.frame, "Draw this frame (0 = t = 0); default: the last frame");
  time->excludes(frame);
  frame->excludes(time);
  cmd->add_option("--dem", o.dem,
                  "DEM fields file (e.g. config/reference/dem/fields_W40_D6.txt): draw the DEM field of the window "
                  "holding the frame beside the model's mean over that window")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--out", o.out, "PNG file to write")->required();
  cmd->add_option("--size", o.size, "Picture size WxH, px (default: 600 px tall, as wide as the panels need, at most 1800)");
  cmd->add_option("--min", o.min, "Low end of the colour range (default: the smallest value drawn)");
  cmd->add_option("--max", o.max, "High end of the colour range (default: the largest value drawn)");
  cmd->footer(
      "Example (the packing fraction at t = 10 beside the DEM's window (8, 10]):\n"
      "  granflow run config/silo_w40.toml --duration 10 --out w40.h5\n"
      "  granflow plot w40.h5 --field phi --time 10 --dem config/reference/dem/fields_W40_D6.txt -o phi.png");
  return cmd;
}

int plot_command(const PlotOptions& o) {
  const PlotField field = parse_plot_field(o.field);
  if (o.min && o.max && !(*o.min < *o.max))
    throw UsageError(fmt::format("--min {} --max {}: the range is empty", *o.min, *o.max));
  if (!o.size.empty()) parse_size(o.size);  // a bad --size fails before any reading
  const SessionReader session(o.session);
  const size_t index = select_frame(o, session);
  const std::vector<double>& time = session.time();
  const double t = time[index];

  std::vector<PlotPanel> panels;
  PlotLayout layout;
  layout.min = o.min, layout.max = o.max;
  const std::string unit = plot_field_unit(field);
  if (o.dem.empty()) {
    panels.push_back({fmt::format("model, frame {}, t = {:.2f} tau", index, t),
                      model_slice(session.grid(), session.frame(index), field)});
  } else {
    const DemFields dem = read_dem_fields(o.dem);
    if (dem.windows.empty()) throw DataError(fmt::format("{}: no windows", o.dem));
    const double tol = session.max_step() + 1e-9;
    // The window (t_start, t_start + L] holding t; the first for t at or before its start.
    const DemWindow* window = &dem.windows.front();
    for (const DemWindow& w : dem.windows)
      if (t > w.t_start + tol && t <= w.t_start + dem.window_length + tol) window = &w;
    const double t0 = window->t_start, t1 = window->t_start + dem.window_length;
    if (t > t1 + tol)
      throw DataError(fmt::format("{}: no DEM window holds t = {:g} tau (the last ends at {:g})", o.dem, t, t1));
    std::vector<size_t> frames;
    for (size_t f = 0; f < time.size(); ++f)
      if (time[f] > t0 + tol && time[f] <= t1 + tol) frames.push_back(f);
    if (frames.empty()) frames.push_back(index);
    panels.push_back({fmt::format("model, mean of {} frame{} in ({:g}, {:g}] tau", frames.size(),
                                  frames.size() == 1 ? "" : "s", t0, t1),
                      model_slice(session.grid(), mean_frame(session, frames), field)});
    panels.push_back({fmt::format("DEM, window ({:g}, {:g}] tau", t0, t1), dem_slice(dem, *window, field)});
  }
  std::string what = plot_field_name(field);
  if (field == PlotField::pressure) what = "pressure -tr(sigma)/3";
  if (field == PlotField::principal_stress) what = "principal stresses, compressive positive";
  if (field == PlotField::shear_rate) what = "shear rate sqrt(2 D':D')";
  std::string units = unit;
  if (field == PlotField::pressure && !o.dem.empty()) units += "; DEM: (s_xx + s_zz)/2";
  layout.title = fmt::format("{}{}, x-z slice averaged over y", what, units.empty() ? "" : " (" + units + ")");
  if (o.size.empty()) {
    layout.height = 600;
    layout.width = fitted_width(panels, layout.height);
  } else {
    std::tie(layout.width, layout.height) = parse_size(o.size);
  }
  render_plot(panels, field, layout, o.out);
  const auto [lo, hi] = colour_range(panels, layout);
  logger("cli")->info("wrote {} ({}x{} px): {} of frame {} (t = {:g} tau), range {:.4g} .. {:.4g}", o.out, layout.width,
                      layout.height, plot_field_name(field), index, t, lo, hi);
  return 0;
}

}  // namespace granflow
