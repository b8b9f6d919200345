#include "model/packing/packing_metrics.hh"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>

#include "model/packing/sphere_bins.hh"

namespace granflow {

namespace {

constexpr double kPi = 3.14159265358979323846;

double top_of(const Particles& p) {
  double top = 0;
  for (size_t i = 0; i < p.size(); ++i) top = std::max(top, p.z[i]);
  return top + 1;
}

double largest_diameter(const Particles& p) {
  double d = 0;
  for (double v : p.diameter) d = std::max(d, v);
  return d;
}

/// y brought into [0, depth).
std::vector<double> wrapped_y(const Particles& p, double depth) {
  std::vector<double> y(p.y);
  for (double& v : y) v -= depth * std::floor(v / depth);
  return y;
}

/// Y_6m(theta, phi) for m = 0..6 without the e^{i m phi} factor and the common
/// normalisation sqrt(13 / 4pi): sqrt((6-m)!/(6+m)!) P_6^m(cos theta).
std::array<double, 7> legendre6(double c) {
  const double s = std::sqrt(std::max(0.0, 1 - c * c));
  // P_l^m by the standard recurrences, l = 6.
  std::array<double, 7> out{};
  for (int m = 0; m <= 6; ++m) {
    double pmm = 1;  // P_m^m = (-1)^m (2m-1)!! s^m
    for (int k = 1; k <= m; ++k) pmm *= -(2 * k - 1) * s;
    double plm = pmm;
    if (m < 6) {
      double pm1 = c * (2 * m + 1) * pmm;  // P_{m+1}^m
      double p0 = pmm;
      for (int l = m + 2; l <= 6; ++l) {
        const double pl = (c * (2 * l - 1) * pm1 - (l + m - 1) * p0) / (l - m);
        p0 = pm1, pm1 = pl;
      }
      plm = pm1;
    }
    double ratio = 1;  // (6-m)! / (6+m)!
    for (int k = 6 - m + 1; k <= 6 + m; ++k) ratio /= k;
    out[m] = std::sqrt(ratio) * plm;
  }
  return out;
}

}  // namespace

double packing_fraction(const Particles& p, const PackingBox& box, const PackingRegion& r) {
  double v = 0;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.x[i] >= r.x_min && p.x[i] < r.x_max && p.z[i] >= r.z_min && p.z[i] < r.z_max)
      v += kPi / 6 * p.diameter[i] * p.diameter[i] * p.diameter[i];
  return v / ((r.x_max - r.x_min) * (r.z_max - r.z_min) * box.depth);
}

double max_overlap(const Particles& p, const PackingBox& box) {
  if (p.size() == 0) return 0;
  const std::vector<double> y = wrapped_y(p, box.depth);
  SphereBins bins(box.width, box.depth, top_of(p), largest_diameter(p));
  bins.build(p.x.data(), y.data(), p.z.data(), p.size());
  double worst = 0;
  bins.for_each_pair(p.x.data(), y.data(), p.z.data(), [&](int i, int j, double dx, double dy, double dz) {
    const double reach = (p.diameter[i] + p.diameter[j]) / 2, d2 = dx * dx + dy * dy + dz * dz;
    if (d2 < reach * reach) worst = std::max(worst, reach - std::sqrt(d2));
  });
  for (size_t i = 0; i < p.size(); ++i) {
    const double r = p.diameter[i] / 2;
    worst = std::max({worst, r - p.x[i], p.x[i] + r - box.width, r - p.z[i]});
  }
  return worst;
}

double global_q6(const Particles& p, const PackingBox& box, const PackingRegion& region, double cutoff) {
  if (p.size() == 0) return 0;
  const std::vector<double> y = wrapped_y(p, box.depth);
  SphereBins bins(box.width, box.depth, top_of(p), cutoff);
  bins.build(p.x.data(), y.data(), p.z.data(), p.size());
  std::array<std::complex<double>, 7> q{};
  double bonds = 0;
  const auto inside = [&](int i) {
    return p.x[i] >= region.x_min && p.x[i] <= region.x_max && p.z[i] >= region.z_min && p.z[i] <= region.z_max;
  };
  const auto add = [&](double dx, double dy, double dz, double dist, double weight) {
    const auto P = legendre6(dz / dist);
    const double phi = std::atan2(dy, dx);
    for (int m = 0; m <= 6; ++m) q[m] += weight * P[m] * std::polar(1.0, m * phi);
    bonds += weight;
  };
  bins.for_each_pair(p.x.data(), y.data(), p.z.data(), [&](int i, int j, double dx, double dy, double dz) {
    const double d2 = dx * dx + dy * dy + dz * dz;
    if (d2 >= cutoff * cutoff) return;
    const double dist = std::sqrt(d2);
    // A bond counts once for each end inside the region; Y_6m of -b is Y_6m of b (l even).
    const double w = (inside(i) ? 1.0 : 0.0) + (inside(j) ? 1.0 : 0.0);
    if (w > 0) add(dx, dy, dz, dist, w);
  });
  if (bonds == 0) return 0;
  double sum = std::norm(q[0]);
  for (int m = 1; m <= 6; ++m) sum += 2 * std::norm(q[m]);
  // Q6^2 = 4pi/13 sum_m |<Y6m>|^2, and |Y6m|^2 = 13/(4pi) |P-part|^2.
  return std::sqrt(sum) / bonds;
}

std::vector<double> wall_profile(const Particles& p, const PackingBox& box, double z_min, double z_max, double step,
                                 int count) {
  std::vector<double> area(static_cast<size_t>(count), 0.0);
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.z[i] < z_min || p.z[i] > z_max) continue;
    const double r = p.diameter[i] / 2;
    for (double c : {p.x[i], box.width - p.x[i]}) {  // distance of the centre from either wall
      const int k0 = std::max(0, static_cast<int>(std::ceil((c - r) / step)));
      const int k1 = std::min(count - 1, static_cast<int>(std::floor((c + r) / step)));
      for (int k = k0; k <= k1; ++k) {
        const double s = k * step - c;
        area[k] += kPi * std::max(0.0, r * r - s * s);
      }
    }
  }
  const double plane = 2 * box.depth * (z_max - z_min);  // two walls
  for (double& a : area) a /= plane;
  return area;
}

}  // namespace granflow
