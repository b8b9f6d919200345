#include "io/dem_reference.hh"

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <string_view>

#include <fmt/format.h>

#include "io/text_lines.hh"
#include "model/errors.hh"

namespace granflow {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::ifstream open(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw DataError(fmt::format("{}: cannot open the file", path));
  return in;
}

/// Tolerance for cell centres and window spacing (the files print ~5 digits).
constexpr double kTol = 1e-3;

}  // namespace

DemFields parse_dem_fields(std::istream& in, const std::string& source) {
  TextLines lines(in, source);
  struct Row {
    long line;
    int ix, iz;
    DemCell cell;
  };
  std::map<double, std::vector<Row>> by_window;  // t_start -> rows
  std::map<double, long> first_line;              // t_start -> its first line
  double cell = 0;
  long cell_line = 0;
  int nx = 0, nz = 0;
  double last_t = -std::numeric_limits<double>::infinity();
  std::vector<std::string_view> w;
  while (lines.next_words(w)) {
    if (w.size() != 11)
      lines.fail(fmt::format("expected 11 columns (t_window_start ix iz x_center z_center phi vx vz sxx szz sxz), "
                             "found {}",
                             w.size()));
    const double t = lines.number(w[0], "t_window_start");
    if (t < last_t) lines.fail(fmt::format("t_window_start {} is before the previous line's {}", t, last_t));
    last_t = t;
    const int ix = lines.index(w[1], "ix"), iz = lines.index(w[2], "iz");
    const double xc = lines.number(w[3], "x_center"), zc = lines.number(w[4], "z_center");
    if (cell == 0) {
      cell = xc / (ix + 0.5);
      cell_line = lines.line();
      if (!(cell > 0)) lines.fail(fmt::format("x_center {} gives no positive cell size", xc));
    }
    if (std::abs(xc - (ix + 0.5) * cell) > kTol || std::abs(zc - (iz + 0.5) * cell) > kTol)
      lines.fail(fmt::format("cell centre ({}, {}) does not match ix = {}, iz = {} with the cell size {} d of line {}",
                             xc, zc, ix, iz, cell, cell_line));
    DemCell c;
    c.phi = lines.number(w[5], "phi", true);
    c.vx = lines.number(w[6], "vx", true);
    c.vz = lines.number(w[7], "vz", true);
    c.sxx = lines.number(w[8], "sxx", true);
    c.szz = lines.number(w[9], "szz", true);
    c.sxz = lines.number(w[10], "sxz", true);
    by_window[t].push_back({lines.line(), ix, iz, c});
    first_line.emplace(t, lines.line());
    nx = std::max(nx, ix + 1);
    nz = std::max(nz, iz + 1);
  }
  if (by_window.empty()) throw DataError(fmt::format("{}: no data lines", source));

  DemFields f;
  f.nx = nx;
  f.nz = nz;
  f.cell = cell;
  for (auto& [t, rows] : by_window) {
    DemWindow win;
    win.t_start = t;
    win.cells.assign(static_cast<size_t>(nx) * nz, DemCell{kNaN, kNaN, kNaN, kNaN, kNaN, kNaN});
    std::vector<char> seen(win.cells.size(), 0);
    for (const Row& r : rows) {
      const size_t k = static_cast<size_t>(r.iz) * nx + r.ix;
      if (seen[k])
        throw DataError(fmt::format("{}:{}: cell ix = {}, iz = {} of window {} given twice", source, r.line, r.ix,
                                    r.iz, t));
      seen[k] = 1;
      win.cells[k] = r.cell;
    }
    if (rows.size() != win.cells.size())
      throw DataError(fmt::format("{}:{}: window {} has {} cells, not the {} x {} = {} of the grid", source,
                                  first_line[t], t, rows.size(), nx, nz, win.cells.size()));
    f.windows.push_back(std::move(win));
  }
  if (f.windows.size() > 1) {
    f.window_length = f.windows[1].t_start - f.windows[0].t_start;
    for (size_t i = 1; i < f.windows.size(); ++i) {
      const double gap = f.windows[i].t_start - f.windows[i - 1].t_start;
      if (std::abs(gap - f.window_length) > kTol)
        throw DataError(fmt::format("{}:{}: window {} starts {} tau after the previous one, not {} like the first two",
                                    source, first_line[f.windows[i].t_start], f.windows[i].t_start, gap,
                                    f.window_length));
    }
  }
  return f;
}

DemFields read_dem_fields(const std::string& path) {
  std::ifstream in = open(path);
  return parse_dem_fields(in, path);
}

DemDischarge parse_dem_discharge(std::istream& in, const std::string& source) {
  TextLines lines(in, source);
  DemDischarge d;
  std::vector<std::string_view> w;
  while (lines.next_words(w)) {
    if (w.size() != 4) lines.fail(fmt::format("expected 4 columns (t N_out N_in_box rate), found {}", w.size()));
    const double t = lines.number(w[0], "t");
    const double n = lines.number(w[1], "N_out");
    lines.number(w[2], "N_in_box");
    lines.number(w[3], "rate", true);
    if (!d.time.empty() && t <= d.time.back())
      lines.fail(fmt::format("t {} does not follow the previous line's {}", t, d.time.back()));
    d.time.push_back(t);
    d.n_out.push_back(n);
  }
  if (d.time.empty()) throw DataError(fmt::format("{}: no data lines", source));
  return d;
}

DemDischarge read_dem_discharge(const std::string& path) {
  std::ifstream in = open(path);
  return parse_dem_discharge(in, path);
}

}  // namespace granflow
