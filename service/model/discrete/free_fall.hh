// Free fall above the free surface (DESIGN.md §3 "Where the model goes next",
// issue 12 item 4). The continuum carries the particles inside the material;
// a particle left above it (the surface fell away under it, or it was thrown
// off) has nothing to carry it, so it falls ballistically under gravity,
//   z -= v dt + g dt^2 / 2,   v += g dt,
// exact for constant g whatever the discrete interval dt, until it touches a
// particle the continuum carries (or the base or plate). There it stops
// (v = 0) and rejoins the pile: carried by the continuum again.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "model/discrete/particles.hh"

namespace granflow {

/// A particle whose centre is this far above the continuum's free surface
/// (the level set psi, d) is detached: more than a diameter clear of a top
/// layer whose centres sit near psi = 0.
inline constexpr double kDetachedHeight = 1.5;

/// A falling particle at the end of an interval.
struct FallResult {
  double z = 0;      ///< centre height, d
  double speed = 0;  ///< downward speed, d / tau (0 once landed)
  bool landed = false;
};

/// One discrete interval dt (tau) of a particle at height z (d) falling at
/// downward speed `speed` (d / tau) under gravity (d / tau^2). It lands at
/// `landing_z` (the highest centre height below z where it touches something,
/// LandingSurface; -inf when nothing is below) if the fall reaches it.
FallResult fall_through_interval(double z, double speed, double dt, double gravity,
                                 double landing_z = -std::numeric_limits<double>::infinity());

/// The particles a falling one can land on (those the continuum carries),
/// sorted into vertical columns of the container (walls at x = 0 and width,
/// periodic y over depth) at least one contact distance wide.
class LandingSurface {
 public:
  /// Columns for particles of diameter up to max_diameter, d.
  LandingSurface(double width, double depth, double max_diameter);
  /// Sorts the particles with carried[p] != 0 into the columns.
  void build(const Particles& p, const std::vector<std::uint8_t>& carried);
  /// Highest centre height below z_top (d) at which a sphere of `diameter` at
  /// (x, y) touches one of them: max of z_q + sqrt(c^2 - rho^2) over those
  /// with z_q < z_top and horizontal distance rho < c = (d + d_q) / 2, at most
  /// z_top; -inf when none is in reach.
  double landing_height(const Particles& p, double x, double y, double z_top, double diameter) const;

 private:
  int column(int ix, int iy) const { return iy * nx_ + ix; }
  double depth_;
  int nx_, ny_;
  double inv_x_, inv_y_;
  std::vector<std::int32_t> start_;  ///< per column: first index into order_; one more at the end
  std::vector<std::int32_t> order_;  ///< carried particle indices, column by column
};

}  // namespace granflow
