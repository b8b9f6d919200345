#include "overlap_relaxation.hh"

#include <algorithm>
#include <cmath>

#include "verify.hh"

namespace granflow {

OverlapRelaxation::OverlapRelaxation(const WallGeometry& walls) : walls_(walls), cells_(walls.width, walls.depth) {
  set_walls(walls);
}

void OverlapRelaxation::set_walls(const WallGeometry& walls) {
  VERIFY(walls.width == walls_.width && walls.depth == walls_.depth, "the container cross-section is fixed");
  VERIFY(!walls.plate_present || walls.plate_x_max > walls.plate_x_min, "plate needs x_min < x_max");
  walls_ = walls;
}

template <class Push>
void OverlapRelaxation::wall_contacts(double x, double z, double r, Push&& push) const {
  const WallGeometry& w = walls_;
  // Side walls: overlap r - (distance to the wall).
  if (x < r) push(r - x, 1.0, 0.0);
  if (x > w.width - r) push(x - (w.width - r), -1.0, 0.0);

  const bool over_plate = w.plate_present && x >= w.plate_x_min && x <= w.plate_x_max;
  const bool over_slot = w.orifice_open && x > w.slot_x0 && x < w.slot_x1;
  if (!over_plate) {
    if (!over_slot) {
      if (z < r) push(r - z, 0.0, 1.0);  // closed base
    } else {
      // Slot edges: contact lines along y at (x0, 0) and (x1, 0); push away from the edge.
      for (double edge : {w.slot_x0, w.slot_x1}) {
        const double ex = x - edge, ez = z, dist = std::sqrt(ex * ex + ez * ez);
        if (dist < r && dist > 0) push(r - dist, ex / dist, ez / dist);
      }
    }
  }

  if (w.plate_present) {
    const bool inside = x > w.plate_x_min && x < w.plate_x_max && z < w.plate_z;
    if (!inside) {
      // Closest point of the block x_min..x_max, z <= z_p to the centre.
      const double qx = std::clamp(x, w.plate_x_min, w.plate_x_max), qz = std::min(z, w.plate_z);
      const double ex = x - qx, ez = z - qz, dist = std::sqrt(ex * ex + ez * ez);
      if (dist < r) {
        if (dist > 0) push(r - dist, ex / dist, ez / dist);
        else push(r, 0.0, 1.0);  // centre exactly on the top face or edge: up
      }
    } else {
      // Centre inside the block: out through the nearest free face.
      double depth = w.plate_z - z, nx = 0, nz = 1;
      if (w.plate_x_min > 0 && x - w.plate_x_min < depth) depth = x - w.plate_x_min, nx = -1, nz = 0;
      if (w.plate_x_max < w.width && w.plate_x_max - x < depth) depth = w.plate_x_max - x, nx = 1, nz = 0;
      push(r + depth, nx, nz);
    }
  }
}

OverlapMeasure OverlapRelaxation::pass(const Particles& p, double a, std::span<const std::uint8_t> active) {
  VERIFY(active.empty() || active.size() == p.size(), "active mask needs one flag per particle");
  cells_.build(p);
  const size_t n = p.size();
  const bool move = a > 0;
  slot_active_.resize(n);
  for (size_t s = 0; s < n; ++s) slot_active_[s] = active.empty() ? 1 : (active[cells_.index(s)] != 0);
  if (move) {
    disp_x_.assign(n, 0.0), disp_y_.assign(n, 0.0), disp_z_.assign(n, 0.0);
  }
  double* __restrict ux = disp_x_.data();
  double* __restrict uy = disp_y_.data();
  double* __restrict uz = disp_z_.data();
  const std::uint8_t* act = slot_active_.data();

  OverlapMeasure m;
  auto record = [&](double z) {
    ++m.contacts;
    m.badness += z * z;
    m.max_overlap = std::max(m.max_overlap, z);
  };

  // With a mask, bins holding no active particle are not paired with each other.
  if (!active.empty()) cells_.flag_bins(slot_active_, bin_active_);
  cells_.for_each_overlap_sorted([&](uint32_t i, uint32_t j, double dx, double dy, double dz, double dist, double z) {
    const bool ai = act[i], aj = act[j];
    if (!ai && !aj) return;
    record(z);
    if (!move) return;
    // Normal n = (x_j - x_i) / |x_j - x_i|; coincident centres: push along z.
    double nx = 0, ny = 0, nz = 1;
    if (dist > 0) {
      const double inv = 1 / dist;
      nx = dx * inv, ny = dy * inv, nz = dz * inv;
    }
    // Shared a z / 2 each; against an inactive particle the active one takes all of a z.
    const double share = (ai && aj) ? 0.5 * a * z : a * z;
    if (ai) ux[i] -= share * nx, uy[i] -= share * ny, uz[i] -= share * nz;
    if (aj) ux[j] += share * nx, uy[j] += share * ny, uz[j] += share * nz;
  }, active.empty() ? nullptr : bin_active_.data());

  const std::vector<double>& sx = cells_.sorted_x();
  const std::vector<double>& sz = cells_.sorted_z();
  const std::vector<double>& sr = cells_.sorted_radius();
  for (size_t s = 0; s < n; ++s) {
    if (!act[s]) continue;
    wall_contacts(sx[s], sz[s], sr[s], [&](double z, double nx, double nz) {
      record(z);
      if (move) ux[s] += a * z * nx, uz[s] += a * z * nz;  // a wall pushes alone by a z
    });
  }
  return m;
}

RelaxationReport OverlapRelaxation::relax(Particles& p, const RelaxationParams& params,
                                          std::span<const std::uint8_t> active) {
  VERIFY(params.a > 0 && params.a <= 1, "relaxation factor a must be in (0, 1]");
  VERIFY(params.sweeps >= 0, "sweep count must not be negative");
  RelaxationReport report;
  const double depth = walls_.depth;
  for (bool first = true;; first = false) {
    const bool last_possible = report.sweeps == params.sweeps;
    const OverlapMeasure m = pass(p, last_possible ? 0.0 : params.a, active);
    if (first) {
      report.contacts_before = m.contacts;
      report.max_overlap_before = m.max_overlap;
      report.badness_before = m.badness;
    }
    if (last_possible || m.max_overlap <= params.tolerance) {
      report.max_overlap_after = m.max_overlap;
      report.badness_after = m.badness;
      break;
    }
    // Jacobi: every displacement of the sweep applied together.
    for (size_t s = 0, n = p.size(); s < n; ++s) {
      if (!slot_active_[s]) continue;
      const size_t i = cells_.index(s);
      p.x[i] += disp_x_[s];
      p.z[i] += disp_z_[s];
      const double y = p.y[i] + disp_y_[s];
      p.y[i] = y - depth * std::floor(y / depth);
    }
    ++report.sweeps;
  }
  return report;
}

OverlapMeasure OverlapRelaxation::measure(const Particles& p, std::span<const std::uint8_t> active) {
  return pass(p, 0.0, active);
}

}  // namespace granflow
