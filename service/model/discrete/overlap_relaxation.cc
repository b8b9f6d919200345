#include "model/discrete/overlap_relaxation.hh"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/verify.hh"

namespace granflow {

OverlapRelaxation::OverlapRelaxation(const WallGeometry& walls, double skin)
    : walls_(walls), pairs_(walls.width, walls.depth, skin) {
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

void OverlapRelaxation::load(const Particles& p, std::span<const std::uint8_t> active) {
  VERIFY(active.empty() || active.size() == p.size(), "active mask needs one flag per particle");
  const double depth = walls_.depth;
  const auto gather = [&] {
    const size_t n = p.size();
    x_.resize(n), y_.resize(n), z_.resize(n), r_.resize(n), slot_active_.resize(n);
    for_slot_blocks([&](size_t first, size_t end) {
      for (size_t s = first; s < end; ++s) {
        const size_t i = pairs_.index(s);
        x_[s] = p.x[i], z_[s] = p.z[i], r_[s] = 0.5 * p.diameter[i];
        y_[s] = p.y[i] - depth * std::floor(p.y[i] / depth);
        slot_active_[s] = active.empty() ? 1 : (active[i] != 0);
      }
    });
  };
  if (!pairs_.matches(p, active)) {
    pairs_.build(p, active, pool_);
    gather();
    return;
  }
  gather();
  if (!pairs_.still_complete(x_.data(), y_.data(), z_.data(), pool_)) {
    pairs_.build(p, active, pool_);
    gather();
  }
}

void OverlapRelaxation::store(Particles& p) {
  for_slot_blocks([&](size_t first, size_t end) {
    for (size_t s = first; s < end; ++s) {
      if (!slot_active_[s]) continue;
      const size_t i = pairs_.index(s);
      p.x[i] = x_[s], p.y[i] = y_[s], p.z[i] = z_[s];
    }
  });
}

void OverlapRelaxation::for_slot_blocks(const std::function<void(size_t, size_t)>& task) {
  for_ranges(pool_, x_.size(), kBlockSlots, task);
}

OverlapMeasure OverlapRelaxation::pass(double a) {
  const size_t n = x_.size();
  if (a > 0) disp_x_.resize(n), disp_y_.resize(n), disp_z_.resize(n);
  block_measure_.assign((n + kBlockSlots - 1) / kBlockSlots, OverlapMeasure{});
  for_slot_blocks([&](size_t first, size_t) { block_measure_[first / kBlockSlots] = pass_block(first / kBlockSlots, a); });
  OverlapMeasure m;  // in block order: the same bits for any thread count
  for (const OverlapMeasure& b : block_measure_) {
    m.contacts += b.contacts;
    m.badness += b.badness;
    m.max_overlap = std::max(m.max_overlap, b.max_overlap);
  }
  return m;
}

OverlapMeasure OverlapRelaxation::pass_block(size_t block, double a) {
  const size_t first = block * kBlockSlots, stop = std::min(x_.size(), first + kBlockSlots);
  const bool move = a > 0;
  const double* __restrict x = x_.data();
  const double* __restrict y = y_.data();
  const double* __restrict z = z_.data();
  const double* __restrict r = r_.data();
  const std::uint8_t* __restrict act = slot_active_.data();
  const std::uint32_t* __restrict start = pairs_.starts();
  const std::uint32_t* __restrict neighbour = pairs_.neighbours();
  const double depth = walls_.depth, half_depth = 0.5 * depth;

  OverlapMeasure m;
  auto record = [&m](double ov) {
    ++m.contacts;
    m.badness += ov * ov;
    m.max_overlap = std::max(m.max_overlap, ov);
  };

  for (size_t s = first; s < stop; ++s) {
    if (!act[s]) continue;
    const double xi = x[s], yi = y[s], zi = z[s], ri = r[s];
    double ux = 0, uy = 0, uz = 0;  // this particle's push, gathered over its row
    for (std::uint32_t k = start[s], end = start[s + 1]; k < end; ++k) {
      const std::uint32_t j = neighbour[k];
      const double dx = x[j] - xi, dz = z[j] - zi;
      double dy = y[j] - yi;
      dy += (dy < -half_depth ? depth : 0.0) - (dy > half_depth ? depth : 0.0);  // minimum image
      const double reach = ri + r[j], d2 = dx * dx + dy * dy + dz * dz;
      if (d2 >= reach * reach) continue;  // listed within the skin, not touching
      const double dist = std::sqrt(d2), ov = reach - dist;
      if (!act[j] || j > s) record(ov);  // each pair once
      if (!move) continue;
      // Shared a z / 2 each; against an inactive particle the active one takes all of a z.
      const double share = act[j] ? 0.5 * a * ov : a * ov;
      if (dist > 0) {
        // Along n = (x_j - x_i) / |x_j - x_i|.
        const double w = share / dist;
        ux -= w * dx, uy -= w * dy, uz -= w * dz;
      } else {
        // Coincident centres: along z, the lower particle index pushed down
        // (the pair's two pushes stay opposite).
        uz -= pairs_.index(s) < pairs_.index(j) ? share : -share;
      }
    }
    wall_contacts(xi, zi, ri, [&](double ov, double nx, double nz) {
      record(ov);
      ux += a * ov * nx, uz += a * ov * nz;  // a wall pushes alone by a z
    });
    if (move) disp_x_[s] = ux, disp_y_[s] = uy, disp_z_[s] = uz;
  }
  return m;
}

RelaxationReport OverlapRelaxation::relax(Particles& p, const RelaxationParams& params,
                                          std::span<const std::uint8_t> active) {
  VERIFY(params.a > 0 && params.a <= 1, "relaxation factor a must be in (0, 1]");
  VERIFY(params.sweeps >= 0, "sweep count must not be negative");
  RelaxationReport report;
  const double depth = walls_.depth;
  load(p, active);
  for (bool first = true;; first = false) {
    // The sweeps move particles too: rebuild once the list may miss a contact.
    if (!first && !pairs_.still_complete(x_.data(), y_.data(), z_.data(), pool_)) {
      store(p);
      load(p, active);
    }
    const bool last_possible = report.sweeps == params.sweeps;
    const OverlapMeasure m = pass(last_possible ? 0.0 : params.a);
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
    for_slot_blocks([&](size_t first, size_t end) {
      for (size_t s = first; s < end; ++s) {
        if (!slot_active_[s]) continue;
        x_[s] += disp_x_[s];
        z_[s] += disp_z_[s];
        const double yn = y_[s] + disp_y_[s];
        y_[s] = yn - depth * std::floor(yn / depth);
      }
    });
    ++report.sweeps;
    if (!params.measure_after && report.sweeps == params.sweeps) {
      report.max_overlap_after = report.badness_after = std::numeric_limits<double>::quiet_NaN();
      break;
    }
  }
  store(p);
  return report;
}

OverlapMeasure OverlapRelaxation::measure(const Particles& p, std::span<const std::uint8_t> active) {
  load(p, active);
  return pass(0.0);
}

}  // namespace granflow
