#include "model/discrete/free_fall.hh"

#include <algorithm>
#include <cmath>

namespace granflow {

FallResult fall_through_interval(double z, double speed, double dt, double gravity, double landing_z) {
  const double z_end = z - (speed * dt + 0.5 * gravity * dt * dt);
  if (z_end <= landing_z) return {std::min(landing_z, z), 0.0, true};
  return {z_end, speed + gravity * dt, false};
}

LandingSurface::LandingSurface(double width, double depth, double max_diameter) : depth_(depth) {
  nx_ = std::max(1, int(std::floor(width / max_diameter)));
  ny_ = std::max(1, int(std::floor(depth / max_diameter)));
  inv_x_ = nx_ / width, inv_y_ = ny_ / depth;
}

void LandingSurface::build(const Particles& p, const std::vector<std::uint8_t>& carried) {
  start_.assign(size_t(nx_) * ny_ + 1, 0);
  std::vector<std::int32_t> col(p.size(), -1);
  for (size_t n = 0; n < p.size(); ++n) {
    if (!carried[n]) continue;
    const int ix = std::clamp(int(p.x[n] * inv_x_), 0, nx_ - 1), iy = std::clamp(int(p.y[n] * inv_y_), 0, ny_ - 1);
    col[n] = column(ix, iy);
    ++start_[col[n] + 1];
  }
  for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  order_.assign(start_.back(), 0);
  std::vector<std::int32_t> next(start_.begin(), start_.end() - 1);
  for (size_t n = 0; n < p.size(); ++n)
    if (col[n] >= 0) order_[next[col[n]]++] = std::int32_t(n);
}

double LandingSurface::landing_height(const Particles& p, double x, double y, double z_top, double diameter) const {
  double best = -std::numeric_limits<double>::infinity();
  const int ix = std::clamp(int(x * inv_x_), 0, nx_ - 1), iy = std::clamp(int(y * inv_y_), 0, ny_ - 1);
  // Columns are at least a contact distance wide: the 3 x 3 around (x, y),
  // each once (fewer than 3 columns in y: all of them).
  const int y_first = ny_ < 3 ? 0 : iy - 1, y_last = ny_ < 3 ? ny_ - 1 : iy + 1;
  for (int jy = y_first; jy <= y_last; ++jy)
    for (int jx = std::max(0, ix - 1); jx <= std::min(nx_ - 1, ix + 1); ++jx) {
      const int c = column(jx, (jy + ny_) % ny_);
      for (int a = start_[c]; a < start_[c + 1]; ++a) {
        const int q = order_[a];
        if (!(p.z[q] < z_top)) continue;
        double dy = std::abs(p.y[q] - y);
        dy = std::min(dy, depth_ - dy);
        const double dx = p.x[q] - x, contact = 0.5 * (diameter + p.diameter[q]);
        const double rho2 = dx * dx + dy * dy;
        if (rho2 < contact * contact) best = std::max(best, p.z[q] + std::sqrt(contact * contact - rho2));
      }
    }
  return std::min(best, z_top);
}

}  // namespace granflow
