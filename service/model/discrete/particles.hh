// Particles: the discrete half of the model, stored as structure of arrays
// (one vector per attribute, index = particle). Positions in d, in the
// container frame (x across 0..width, y periodic 0..depth, z up from the base);
// diameters in d; ids are unique and stay with a particle for its whole life
// (so a particle can be followed through snapshots).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace granflow {

struct Particles {
  std::vector<double> x, y, z;       ///< centre, d
  std::vector<double> diameter;      ///< d
  std::vector<std::int64_t> id;      ///< unique, stable

  size_t size() const { return x.size(); }
  void reserve(size_t n) {
    x.reserve(n), y.reserve(n), z.reserve(n), diameter.reserve(n), id.reserve(n);
  }
  void add(double px, double py, double pz, double d, std::int64_t pid) {
    x.push_back(px), y.push_back(py), z.push_back(pz), diameter.push_back(d), id.push_back(pid);
  }
  /// Removes particle n by moving the last one into its place (order not kept).
  void remove(size_t n) {
    const size_t last = size() - 1;
    x[n] = x[last], y[n] = y[last], z[n] = z[last], diameter[n] = diameter[last], id[n] = id[last];
    x.pop_back(), y.pop_back(), z.pop_back(), diameter.pop_back(), id.pop_back();
  }
  /// Total solid volume, d^3 (sum of pi d^3 / 6).
  double volume() const;
};

}  // namespace granflow
