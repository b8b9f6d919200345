// Verification 5 of issue 3: drainage of the DEM reference silo (W = 40 d,
// depth 8, slot 6 d, from the LAMMPS packing packing_W40.txt: the shipped
// scene config/silo_w40.toml). The discharge rate must become steady (the two
// halves of 5-20 tau within 10 % of each other) and lie within 10 % of the
// DEM's 72.3 particles per tau (the defaults give 68.6: -5 %); the flowing
// zone must widen with height and its width match the DEM's (FWHM of -v_z
// 4.4, 8.5 and 16.1 d at z = 0.5, 5.5 and 10.5, from
// ../shared/reference/dem/README.md) within 25 % at each height (the defaults
// give 3.8, 10.3, 13.4 d: -14 %, +21 %, -17 %; the local rheology has no
// length scale to set the width, issue 12).
#include <gtest/gtest.h>

#include <cmath>

#include "io/packing_file.hh"
#include "io/scene_file.hh"
#include "model/coupled_model.hh"

namespace granflow {
namespace {

/// Least-squares slope of the cumulative count over [t0, t1], from the record
/// (time, cumulative count) sampled at the given times.
double slope(const std::vector<double>& t, const std::vector<double>& n, double t0, double t1) {
  double st = 0, sn = 0, stt = 0, stn = 0;
  int m = 0;
  for (size_t q = 0; q < t.size(); ++q) {
    if (t[q] < t0 - 1e-9 || t[q] > t1 + 1e-9) continue;
    st += t[q], sn += n[q], stt += t[q] * t[q], stn += t[q] * n[q], ++m;
  }
  return (m * stn - st * sn) / (m * stt - st * st);
}

/// -u_z at (x, z) by bilinear interpolation of the node velocities (ny = 1).
double down_speed(const ContinuumSolver& c, double x, double z) {
  const Grid& g = c.grid();
  const double fx = std::clamp(x / g.h, 0.0, double(g.nx) - 1e-9), fz = std::clamp(z / g.h, 0.0, double(g.nz) - 1e-9);
  const int i = int(fx), k = int(fz);
  const double a = fx - i, b = fz - k;
  auto uz = [&](int ii, int kk) { return c.node_velocity()[3 * g.node(ii, 0, kk) + 2]; };
  return -((1 - a) * (1 - b) * uz(i, k) + a * (1 - b) * uz(i + 1, k) + (1 - a) * b * uz(i, k + 1) + a * b * uz(i + 1, k + 1));
}

/// Full width at half maximum of a profile sampled at spacing dx from x = 0.
double fwhm(const std::vector<double>& v, double dx) {
  const size_t peak = size_t(std::max_element(v.begin(), v.end()) - v.begin());
  const double half = 0.5 * v[peak];
  size_t l = peak, r = peak;
  while (l > 0 && v[l - 1] > half) --l;
  while (r + 1 < v.size() && v[r + 1] > half) ++r;
  const double xl = l > 0 ? (l - 1 + (half - v[l - 1]) / (v[l] - v[l - 1])) * dx : 0.0;
  const double xr = r + 1 < v.size() ? (r + (v[r] - half) / (v[r] - v[r + 1])) * dx : (v.size() - 1) * dx;
  return xr - xl;
}

TEST(DrainageW40, SteadyDischargeNearDemAndWideningFlowZone) {
  const Scene s = load_scene(GRANFLOW_SOURCE_DIR "/config/silo_w40.toml");
  Particles packing = read_packing_file(s.packing.source, {s.container.width, s.container.depth, s.container.height});
  ASSERT_EQ(packing.size(), 14784u);
  CoupledModel model(s, std::move(packing));
  model.relax_to_equilibrium();
  const double dx = 0.1;
  const std::vector<double> heights = {0.5, 5.5, 10.5};
  std::vector<std::vector<double>> profile(heights.size(), std::vector<double>(size_t(40.0 / dx) + 1, 0.0));
  std::vector<double> times, counts;
  int samples = 0;
  for (int n = 1; n <= 200; ++n) {
    const double t = 0.1 * n;
    model.advance_to(t);
    times.push_back(t);
    counts.push_back(double(model.discharged()));
    if (t < 5.0 - 1e-9) continue;
    ++samples;
    for (size_t h = 0; h < heights.size(); ++h)
      for (size_t q = 0; q < profile[h].size(); ++q) profile[h][q] += down_speed(model.continuum(), q * dx, heights[h]);
  }
  const double rate = slope(times, counts, 5.0, 20.0);
  const double first = slope(times, counts, 5.0, 12.5), second = slope(times, counts, 12.5, 20.0);
  std::vector<double> widths;
  for (auto& p : profile) {
    for (double& v : p) v /= samples;
    widths.push_back(fwhm(p, dx));
  }
  std::printf("discharge %.1f per tau (DEM 72.3, ratio %.2f); halves %.1f and %.1f; %ld discrete steps\n", rate,
              rate / 72.3, first, second, model.discrete_steps());
  std::printf("FWHM of -v_z at z = 0.5, 5.5, 10.5: %.1f, %.1f, %.1f d (DEM 4.4, 8.5, 16.1); peaks %.2f %.2f %.2f\n",
              widths[0], widths[1], widths[2], *std::max_element(profile[0].begin(), profile[0].end()),
              *std::max_element(profile[1].begin(), profile[1].end()),
              *std::max_element(profile[2].begin(), profile[2].end()));
  EXPECT_EQ(model.particles().size() + size_t(model.discharged()), 14784u);
  EXPECT_NEAR(first / second, 1.0, 0.1);
  EXPECT_NEAR(rate / 72.3, 1.0, 0.10);
  EXPECT_LT(widths[0], widths[1]);
  EXPECT_LT(widths[1], widths[2]);
  const double dem_widths[] = {4.4, 8.5, 16.1};
  for (size_t h = 0; h < heights.size(); ++h)
    EXPECT_NEAR(widths[h] / dem_widths[h], 1.0, 0.25) << "FWHM at z = " << heights[h] << ": " << widths[h]
                                                      << " d against the DEM's " << dem_widths[h];
}

}  // namespace
}  // namespace granflow
