#include "io/dem_comparison.hh"

#include <cmath>

#include <fmt/format.h>

#include "model/errors.hh"

namespace granflow {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool finite(double v) { return std::isfinite(v); }

/// Calls f(ix, iz, q) for every reference cell, q = iz * nx + ix.
template <class F>
void for_each_cell(int nx, int nz, F&& f) {
  for (int iz = 0; iz < nz; ++iz)
    for (int ix = 0; ix < nx; ++ix) f(ix, iz, static_cast<size_t>(iz) * nx + ix);
}

/// Accumulates sum (m - d)^2 and sum d^2 for a relative L2 error.
struct L2 {
  double diff = 0, ref = 0;
  int cells = 0;
  void add(double m, double d) {
    diff += (m - d) * (m - d);
    ref += d * d;
  }
  Metric metric() const {
    Metric out;
    out.cells = cells;
    if (cells > 0) out.value = ref > 0 ? std::sqrt(diff / ref) : (diff > 0 ? INFINITY : 0.0);
    return out;
  }
};

}  // namespace

GridMapping map_geometry(const SessionGrid& g, const DemFields& dem) {
  for (int a = 0; a < 3; ++a)
    if (g.origin[a] != 0)
      throw DataError(fmt::format("the session grid's origin is ({}, {}, {}) d, not 0, 0, 0 like the reference",
                                  g.origin[0], g.origin[1], g.origin[2]));
  if (!(g.h > 0) || g.nx <= 0 || g.ny <= 0 || g.nz <= 0)
    throw DataError(fmt::format("the session grid is empty or has no spacing (nx {}, ny {}, nz {}, h {} d)", g.nx,
                                g.ny, g.nz, g.h));
  // A finer grid (h = c / n) or a coarser one (h = n c), n an integer.
  const double fine = dem.cell / g.h, coarse = g.h / dem.cell;
  const long n_fine = std::lround(fine), n_coarse = std::lround(coarse);
  const bool is_fine = n_fine >= 1 && std::abs(fine - n_fine) <= 1e-6 * fine;
  const bool is_coarse = n_coarse >= 2 && std::abs(coarse - n_coarse) <= 1e-6 * coarse;
  if (!is_fine && !is_coarse)
    throw DataError(fmt::format(
        "grids differ: the model's h = {} d does not divide the reference cell {} d and is not a multiple of it "
        "(ratio {:.4g}); the comparison needs h = {} / n or {} n for an integer n (e.g. {}, {}, {})",
        g.h, dem.cell, fine, dem.cell, dem.cell, dem.cell / 2, dem.cell, 2 * dem.cell));
  const double model_w = g.nx * g.h, ref_w = dem.nx * dem.cell;
  if (std::abs(model_w - ref_w) > 1e-6 * ref_w)
    throw DataError(fmt::format("grids differ: the model is {} d wide ({} cells of {} d), the reference {} d ({} "
                                "cells of {} d)",
                                model_w, g.nx, g.h, ref_w, dem.nx, dem.cell));
  const double model_h = g.nz * g.h, ref_h = dem.nz * dem.cell;
  if (model_h < ref_h - 1e-6 * ref_h)
    throw DataError(fmt::format("grids differ: the model grid is {} d high ({} cells of {} d), below the "
                                "reference's {} d ({} cells of {} d)",
                                model_h, g.nz, g.h, ref_h, dem.nz, dem.cell));
  GridMapping m;
  m.model_per_ref = is_fine ? static_cast<int>(n_fine) : 1;
  m.ref_per_model = is_fine ? 1 : static_cast<int>(n_coarse);
  m.ref_nx = dem.nx;
  m.ref_nz = dem.nz;
  m.model_nx = g.nx;
  m.model_ny = g.ny;
  m.model_nz = g.nz;
  return m;
}

WindowAverage::WindowAverage(const GridMapping& mapping) : m_(mapping) {
  const size_t n = static_cast<size_t>(m_.ref_nx) * m_.ref_nz;
  for (auto* v : {&phi_, &phi_vx_, &phi_vz_, &sxx_, &szz_, &sxz_}) v->assign(n, 0.0);
  samples_per_cell_ = double(m_.model_per_ref) * m_.model_per_ref * m_.model_ny;
}

void WindowAverage::add(const SessionFrame& f) {
  const int r = m_.model_per_ref, s = m_.ref_per_model, nx = m_.model_nx, ny = m_.model_ny;
  // Reference cell (qx, qz) samples model columns i0 .. i0 + r - 1 and rows k0 .. k0 + r - 1:
  // the r x r cells inside it (s = 1), or the one cell containing it (r = 1).
  for (int qz = 0; qz < m_.ref_nz; ++qz)
    for (int qx = 0; qx < m_.ref_nx; ++qx) {
      const size_t q = static_cast<size_t>(qz) * m_.ref_nx + qx;  // reference cell
      const int i0 = qx * r / s, k0 = qz * r / s;
      for (int k = k0; k < k0 + r; ++k)
        for (int j = 0; j < ny; ++j)
          for (int i = i0; i < i0 + r; ++i) {
            const size_t c = (static_cast<size_t>(k) * ny + j) * nx + i;  // model cell
            const double phi = f.phi[c];
            phi_[q] += phi;
            phi_vx_[q] += phi * f.velocity[3 * c + 0];
            phi_vz_[q] += phi * f.velocity[3 * c + 2];
            sxx_[q] -= f.stress[6 * c + 0];  // compressive positive = -Cauchy
            szz_[q] -= f.stress[6 * c + 2];
            sxz_[q] -= f.stress[6 * c + 4];
          }
    }
  ++frames_;
}

std::vector<DemCell> WindowAverage::mean() const {
  std::vector<DemCell> out(phi_.size(), DemCell{kNaN, kNaN, kNaN, kNaN, kNaN, kNaN});
  if (frames_ == 0) return out;
  const double n = samples_per_cell_ * frames_;
  for (size_t q = 0; q < out.size(); ++q) {
    DemCell& c = out[q];
    c.phi = phi_[q] / n;
    c.vx = phi_[q] > 0 ? phi_vx_[q] / phi_[q] : 0.0;
    c.vz = phi_[q] > 0 ? phi_vz_[q] / phi_[q] : 0.0;
    c.sxx = sxx_[q] / n;
    c.szz = szz_[q] / n;
    c.sxz = sxz_[q] / n;
  }
  return out;
}

std::vector<DemCell> time_average(const std::vector<std::vector<DemCell>>& windows) {
  if (windows.empty()) return {};
  const size_t n = windows.front().size();
  std::vector<DemCell> out(n, DemCell{kNaN, kNaN, kNaN, kNaN, kNaN, kNaN});
  for (size_t q = 0; q < n; ++q) {
    auto mean_of = [&](double DemCell::*field) {
      double s = 0;
      int k = 0;
      for (const auto& w : windows)
        if (finite(w[q].*field)) s += w[q].*field, ++k;
      return k ? s / k : kNaN;
    };
    auto weighted = [&](double DemCell::*field) {
      double s = 0, wsum = 0;
      int k = 0;
      for (const auto& w : windows)
        if (finite(w[q].*field) && finite(w[q].phi)) s += w[q].phi * (w[q].*field), wsum += w[q].phi, ++k;
      if (!k) return kNaN;
      return wsum > 0 ? s / wsum : 0.0;
    };
    out[q].phi = mean_of(&DemCell::phi);
    out[q].sxx = mean_of(&DemCell::sxx);
    out[q].szz = mean_of(&DemCell::szz);
    out[q].sxz = mean_of(&DemCell::sxz);
    out[q].vx = weighted(&DemCell::vx);
    out[q].vz = weighted(&DemCell::vz);
  }
  return out;
}

CellClass classify_cell(const DemCell& m, const DemCell& d, int ix, int iz, int nx) {
  CellClass c;
  if (!finite(d.phi)) return c;
  c.velocity_material = d.phi > kMaterialPhi && finite(d.vx) && finite(d.vz) && finite(m.vx) && finite(m.vz);
  c.velocity_flowing = c.velocity_material && std::hypot(d.vx, d.vz) > kFlowingSpeed;
  const bool interior = ix >= 1 && ix <= nx - 2 && iz >= 1 && d.phi > kInteriorPhi;
  c.phi = interior && finite(m.phi);
  c.stress = interior && finite(d.sxx) && finite(d.szz) && finite(d.sxz) && finite(m.sxx) && finite(m.szz) &&
             finite(m.sxz);
  return c;
}

FieldMetrics compare_fields(const std::vector<DemCell>& model, const std::vector<DemCell>& dem, int nx, int nz) {
  L2 vmat, vflow, s, sxx, szz, sxz;
  double phi_sum = 0;
  int phi_cells = 0;
  for_each_cell(nx, nz, [&](int ix, int iz, size_t q) {
    const DemCell& m = model[q];
    const DemCell& d = dem[q];
    const CellClass c = classify_cell(m, d, ix, iz, nx);
    if (c.velocity_material) vmat.add(m.vx, d.vx), vmat.add(m.vz, d.vz), ++vmat.cells;
    if (c.velocity_flowing) vflow.add(m.vx, d.vx), vflow.add(m.vz, d.vz), ++vflow.cells;
    if (c.phi) phi_sum += std::abs(m.phi - d.phi), ++phi_cells;
    if (c.stress) {
      s.add(m.sxx, d.sxx), s.add(m.szz, d.szz), s.add(m.sxz, d.sxz), ++s.cells;
      sxx.add(m.sxx, d.sxx), ++sxx.cells;
      szz.add(m.szz, d.szz), ++szz.cells;
      sxz.add(m.sxz, d.sxz), ++sxz.cells;
    }
  });
  FieldMetrics out;
  out.velocity_material = vmat.metric();
  out.velocity_flowing = vflow.metric();
  out.phi.cells = phi_cells;
  if (phi_cells) out.phi.value = phi_sum / phi_cells;
  out.stress = s.metric();
  out.stress_xx = sxx.metric();
  out.stress_zz = szz.metric();
  out.stress_xz = sxz.metric();
  return out;
}

std::string cell_table(const std::vector<DemCell>& model, const std::vector<DemCell>& reference, int nx, int nz,
                       double cell) {
  // The flowing velocity error's numerator, to give each cell its share.
  double flowing_sum = 0;
  const auto squared_error = [](const DemCell& m, const DemCell& d) {
    return (m.vx - d.vx) * (m.vx - d.vx) + (m.vz - d.vz) * (m.vz - d.vz);
  };
  for_each_cell(nx, nz, [&](int ix, int iz, size_t q) {
    if (classify_cell(model[q], reference[q], ix, iz, nx).velocity_flowing)
      flowing_sum += squared_error(model[q], reference[q]);
  });
  std::string out =
      "# granflow compare --cells: the time-averaged fields per reference cell, model (_m) beside the reference "
      "(_r)\n"
      "# units: phi; v sqrt(g d); stress m g / d^2, compressive positive. in_flowing / in_phi / in_stress: the "
      "cell\n"
      "# counts in the velocity_flowing / phi / stress metric; v_share: its part of the flowing velocity error's "
      "sum\n"
      "# of squares (the shares add up to 1; nan outside the flowing cells, and everywhere if that sum is 0)\n"
      "# ix iz x z phi_m phi_r vx_m vx_r vz_m vz_r sxx_m sxx_r szz_m szz_r sxz_m sxz_r in_flowing in_phi in_stress "
      "v_share\n";
  for_each_cell(nx, nz, [&](int ix, int iz, size_t q) {
    const DemCell& m = model[q];
    const DemCell& r = reference[q];
    const CellClass c = classify_cell(m, r, ix, iz, nx);
    const double share = c.velocity_flowing && flowing_sum > 0 ? squared_error(m, r) / flowing_sum : kNaN;
    out += fmt::format("{} {} {:g} {:g} {:.6g} {:.6g} {:.6g} {:.6g} {:.6g} {:.6g} {:.6g} {:.6g} {:.6g} {:.6g} "
                       "{:.6g} {:.6g} {} {} {} {:.6g}\n",
                       ix, iz, (ix + 0.5) * cell, (iz + 0.5) * cell, m.phi, r.phi, m.vx, r.vx, m.vz, r.vz, m.sxx,
                       r.sxx, m.szz, r.szz, m.sxz, r.sxz, int(c.velocity_flowing), int(c.phi), int(c.stress), share);
  });
  return out;
}

RateFit least_squares_slope(const std::vector<double>& t, const std::vector<double>& n, double t_from, double t_to) {
  double st = 0, sn = 0, stt = 0, stn = 0;
  int k = 0;
  for (size_t i = 0; i < t.size() && i < n.size(); ++i)
    if (t[i] >= t_from && t[i] <= t_to) st += t[i], sn += n[i], stt += t[i] * t[i], stn += t[i] * n[i], ++k;
  RateFit fit;
  fit.points = k;
  if (k >= 2) {
    const double denom = k * stt - st * st;
    if (denom > 0) fit.slope = (k * stn - st * sn) / denom;
  }
  return fit;
}

}  // namespace granflow
