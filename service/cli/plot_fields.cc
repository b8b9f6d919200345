#include "cli/plot_fields.hh"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "model/errors.hh"

namespace granflow {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// DEM cells below this packing fraction hold too few particles to show.
constexpr double kDemMinPhi = 0.1;
/// y-mean plate fraction from which a model cell is drawn as the solid plate.
constexpr double kSolidCell = 0.5;

/// An x-z slice of cell-centre velocities (NaN where there is no material).
struct VelocitySlice {
  int nx = 0, nz = 0;
  double cell = 0;
  std::vector<double> vx, vz;
};

/// d(v)/d(axis) at cell (i, k) of a slice: centred between the two neighbours
/// along the axis when both hold material, one-sided with the one that does,
/// 0 when neither does.
double derivative(const VelocitySlice& s, const std::vector<double>& v, int i, int k, int di, int dk) {
  auto at = [&](int ii, int kk) {
    if (ii < 0 || ii >= s.nx || kk < 0 || kk >= s.nz) return kNaN;
    return v[size_t(kk) * s.nx + ii];
  };
  const double here = at(i, k), plus = at(i + di, k + dk), minus = at(i - di, k - dk);
  if (std::isfinite(plus) && std::isfinite(minus)) return (plus - minus) / (2 * s.cell);
  if (std::isfinite(plus)) return (plus - here) / s.cell;
  if (std::isfinite(minus)) return (here - minus) / s.cell;
  return 0.0;
}

/// sqrt(2 D':D') per cell (definition in plot_fields.hh), 1/tau.
std::vector<double> shear_rate(const VelocitySlice& s) {
  std::vector<double> rate(size_t(s.nx) * s.nz, kNaN);
  for (int k = 0; k < s.nz; ++k)
    for (int i = 0; i < s.nx; ++i) {
      const size_t c = size_t(k) * s.nx + i;
      if (!std::isfinite(s.vx[c]) || !std::isfinite(s.vz[c])) continue;
      const double dxx = derivative(s, s.vx, i, k, 1, 0), dzz = derivative(s, s.vz, i, k, 0, 1);
      const double dxz = 0.5 * (derivative(s, s.vx, i, k, 0, 1) + derivative(s, s.vz, i, k, 1, 0));
      const double third = (dxx + dzz) / 3;
      const double dev2 = (dxx - third) * (dxx - third) + third * third + (dzz - third) * (dzz - third) + 2 * dxz * dxz;
      rate[c] = std::sqrt(2 * dev2);
    }
  return rate;
}

}  // namespace

PlotField parse_plot_field(const std::string& name) {
  for (PlotField f : {PlotField::phi, PlotField::speed, PlotField::pressure, PlotField::shear_rate,
                      PlotField::principal_stress})
    if (name == plot_field_name(f)) return f;
  throw UsageError(fmt::format("--field {}: unknown field (phi, speed, pressure, shear_rate or principal_stress)", name));
}

std::string plot_field_name(PlotField field) {
  switch (field) {
    case PlotField::phi: return "phi";
    case PlotField::speed: return "speed";
    case PlotField::pressure: return "pressure";
    case PlotField::shear_rate: return "shear_rate";
    case PlotField::principal_stress: return "principal_stress";
  }
  return "?";
}

std::string plot_field_unit(PlotField field) {
  switch (field) {
    case PlotField::phi: return "";
    case PlotField::speed: return "sqrt(g d)";
    case PlotField::pressure:
    case PlotField::principal_stress: return "m g/d^2";
    case PlotField::shear_rate: return "1/tau";
  }
  return "";
}

PrincipalStress principal_stress(double sxx, double szz, double sxz) {
  const double centre = 0.5 * (sxx + szz), radius = std::hypot(0.5 * (sxx - szz), sxz);
  return {centre + radius, centre - radius, 0.5 * std::atan2(2 * sxz, sxx - szz)};
}

Slice model_slice(const SessionGrid& grid, const SessionFrame& frame, PlotField field) {
  if (!(grid.h > 0) || grid.nx <= 0 || grid.nz <= 0 || grid.ny <= 0) throw DataError("the session grid is empty");
  if (frame.surface.size() != grid.cells()) throw DataError("the session frame has no level set (/frames/surface)");
  Slice s;
  s.nx = grid.nx, s.nz = grid.nz, s.cell = grid.h;
  const size_t n = size_t(s.nx) * s.nz;
  // y-averages over the layers with material at the cell centre.
  std::vector<double> phi(n, 0), solid(n, 0), v[3], sigma[6];
  const bool has_solid = frame.solid.size() == grid.cells();
  for (auto& a : v) a.assign(n, 0);
  for (auto& a : sigma) a.assign(n, 0);
  std::vector<int> layers(n, 0);
  for (int k = 0; k < grid.nz; ++k)
    for (int j = 0; j < grid.ny; ++j)
      for (int i = 0; i < grid.nx; ++i) {
        const size_t cell = (size_t(k) * grid.ny + j) * grid.nx + i, c = size_t(k) * s.nx + i;
        if (has_solid) solid[c] += frame.solid[cell] / grid.ny;
        if (!(frame.surface[cell] < 0)) continue;
        ++layers[c];
        phi[c] += frame.phi[cell];
        for (int q = 0; q < 3; ++q) v[q][c] += frame.velocity[3 * cell + q];
        for (int q = 0; q < 6; ++q) sigma[q][c] += frame.stress[6 * cell + q];
      }
  VelocitySlice vs{s.nx, s.nz, s.cell, std::vector<double>(n, kNaN), std::vector<double>(n, kNaN)};
  s.value.assign(n, kNaN);
  if (field == PlotField::principal_stress) s.sxx = s.szz = s.sxz = std::vector<double>(n, kNaN);
  s.solid.assign(n, 0);
  for (size_t c = 0; c < n; ++c) {
    s.solid[c] = solid[c] >= kSolidCell;
    if (layers[c] == 0 || s.solid[c]) continue;
    const double w = 1.0 / layers[c];
    const double vx = v[0][c] * w, vy = v[1][c] * w, vz = v[2][c] * w;
    vs.vx[c] = vx, vs.vz[c] = vz;
    switch (field) {
      case PlotField::phi: s.value[c] = phi[c] * w; break;
      case PlotField::speed: s.value[c] = std::sqrt(vx * vx + vy * vy + vz * vz); break;
      case PlotField::pressure: s.value[c] = -(sigma[0][c] + sigma[1][c] + sigma[2][c]) * w / 3; break;
      case PlotField::principal_stress:
        // Session stress: xx yy zz yz xz xy, tensile positive.
        s.sxx[c] = -sigma[0][c] * w, s.szz[c] = -sigma[2][c] * w, s.sxz[c] = -sigma[4][c] * w;
        s.value[c] = principal_stress(s.sxx[c], s.szz[c], s.sxz[c]).major;
        break;
      case PlotField::shear_rate: break;
    }
  }
  if (field == PlotField::shear_rate) s.value = shear_rate(vs);
  return s;
}

Slice dem_slice(const DemFields& fields, const DemWindow& window, PlotField field) {
  Slice s;
  s.nx = fields.nx, s.nz = fields.nz, s.cell = fields.cell;
  const size_t n = size_t(s.nx) * s.nz;
  VelocitySlice vs{s.nx, s.nz, s.cell, std::vector<double>(n, kNaN), std::vector<double>(n, kNaN)};
  s.value.assign(n, kNaN);
  if (field == PlotField::principal_stress) s.sxx = s.szz = s.sxz = std::vector<double>(n, kNaN);
  for (size_t c = 0; c < n && c < window.cells.size(); ++c) {
    const DemCell& d = window.cells[c];
    if (!(d.phi >= kDemMinPhi)) continue;
    if (std::isfinite(d.vx) && std::isfinite(d.vz)) vs.vx[c] = d.vx, vs.vz[c] = d.vz;
    switch (field) {
      case PlotField::phi: s.value[c] = d.phi; break;
      case PlotField::speed: s.value[c] = std::hypot(d.vx, d.vz); break;
      case PlotField::pressure: s.value[c] = 0.5 * (d.sxx + d.szz); break;
      case PlotField::principal_stress:
        s.sxx[c] = d.sxx, s.szz[c] = d.szz, s.sxz[c] = d.sxz;
        s.value[c] = principal_stress(d.sxx, d.szz, d.sxz).major;
        break;
      case PlotField::shear_rate: break;
    }
  }
  if (field == PlotField::shear_rate) s.value = shear_rate(vs);
  return s;
}

}  // namespace granflow
