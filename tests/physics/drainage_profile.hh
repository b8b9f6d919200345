// The flowing zone of a draining silo: time-averaged -v_z across the width at
// fixed heights and its full width at half maximum, as test_drainage_w40 and
// tests/bench/drainage_widths measure it against the DEM's FWHM; and the
// shear band over a pushed plate's edge (tests/bench/push_band_widths): the
// FWHM of |dv_z/dx| of the same time-averaged profile.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "model/continuum/continuum_solver.hh"

namespace granflow::test {

/// Least-squares slope of the cumulative count over [t0, t1], from the record
/// (time, cumulative count) sampled at the given times.
inline double slope(const std::vector<double>& t, const std::vector<double>& n, double t0, double t1) {
  double st = 0, sn = 0, stt = 0, stn = 0;
  int m = 0;
  for (size_t q = 0; q < t.size(); ++q) {
    if (t[q] < t0 - 1e-9 || t[q] > t1 + 1e-9) continue;
    st += t[q], sn += n[q], stt += t[q] * t[q], stn += t[q] * n[q], ++m;
  }
  return (m * stn - st * sn) / (m * stt - st * st);
}

/// -u_z at (x, z) by bilinear interpolation of the node velocities (ny = 1).
inline double down_speed(const ContinuumSolver& c, double x, double z) {
  const Grid& g = c.grid();
  const double fx = std::clamp(x / g.h, 0.0, double(g.nx) - 1e-9), fz = std::clamp(z / g.h, 0.0, double(g.nz) - 1e-9);
  const int i = int(fx), k = int(fz);
  const double a = fx - i, b = fz - k;
  auto uz = [&](int ii, int kk) { return c.node_velocity()[3 * g.node(ii, 0, kk) + 2]; };
  return -((1 - a) * (1 - b) * uz(i, k) + a * (1 - b) * uz(i + 1, k) + (1 - a) * b * uz(i, k + 1) + a * b * uz(i + 1, k + 1));
}

/// Full width at half maximum of a profile sampled at spacing dx from x = 0.
inline double fwhm(const std::vector<double>& v, double dx) {
  const size_t peak = size_t(std::max_element(v.begin(), v.end()) - v.begin());
  const double half = 0.5 * v[peak];
  size_t l = peak, r = peak;
  while (l > 0 && v[l - 1] > half) --l;
  while (r + 1 < v.size() && v[r + 1] > half) ++r;
  const double xl = l > 0 ? (l - 1 + (half - v[l - 1]) / (v[l] - v[l - 1])) * dx : 0.0;
  const double xr = r + 1 < v.size() ? (r + (v[r] - half) / (v[r] - v[r + 1])) * dx : (v.size() - 1) * dx;
  return xr - xl;
}

/// |dv/dx| of a profile sampled at spacing dx (centred differences, one-sided
/// at the ends): a shear band's profile, whose fwhm() is the band's width.
inline std::vector<double> abs_gradient(const std::vector<double>& v, double dx) {
  std::vector<double> g(v.size(), 0.0);
  for (size_t q = 0; q < v.size() && v.size() > 1; ++q) {
    const size_t a = q > 0 ? q - 1 : q, b = q + 1 < v.size() ? q + 1 : q;
    g[q] = std::abs(v[b] - v[a]) / ((b - a) * dx);
  }
  return g;
}

/// Sums -v_z across the width (every dx from x = 0) at each height.
class DownSpeedProfiles {
 public:
  DownSpeedProfiles(double width, double dx, std::vector<double> heights)
      : dx_(dx), heights_(std::move(heights)), sums_(heights_.size(), std::vector<double>(size_t(width / dx) + 1, 0.0)) {}
  void add(const ContinuumSolver& c) {
    ++samples_;
    for (size_t h = 0; h < heights_.size(); ++h)
      for (size_t q = 0; q < sums_[h].size(); ++q) sums_[h][q] += down_speed(c, q * dx_, heights_[h]);
  }
  /// The time-averaged profile at height index h.
  std::vector<double> mean(size_t h) const {
    std::vector<double> m = sums_[h];
    for (double& v : m) v /= samples_;
    return m;
  }
  double width(size_t h) const { return fwhm(mean(h), dx_); }
  double peak(size_t h) const {
    const std::vector<double> m = mean(h);
    return *std::max_element(m.begin(), m.end());
  }

 private:
  double dx_;
  std::vector<double> heights_;
  std::vector<std::vector<double>> sums_;
  int samples_ = 0;
};

}  // namespace granflow::test
