// Packing metrics: measures of a static packing in a container (walls at x = 0
// and x = width, periodic y over depth, base z = 0) used to check generated and
// imported packings: packing fraction, largest overlap, bond-orientational order
// and the density profile against a wall.
#pragma once

#include <vector>

#include "model/discrete/particles.hh"

namespace granflow {

/// The container of a packing, d.
struct PackingBox {
  double width = 40.0;  ///< x extent, wall to wall, d
  double depth = 8.0;   ///< periodic y extent, d
};

/// A region of the container: x in [x_min, x_max], z in [z_min, z_max], all y. d.
struct PackingRegion {
  double x_min = 0, x_max = 0, z_min = 0, z_max = 0;
};

/// Solid volume of the particles whose centre lies in `region`, over the
/// region's volume (centre-based, as the DEM reference's phi).
double packing_fraction(const Particles& p, const PackingBox& box, const PackingRegion& region);

/// Largest overlap of two particles (r_i + r_j - distance) or of a particle with a
/// wall or the base (r - distance to it), d; 0 when nothing overlaps.
double max_overlap(const Particles& p, const PackingBox& box);

/// Global bond-orientational order Q6 (Steinhardt): bonds from each particle
/// with centre in `region` to every particle closer than `cutoff` (d); the
/// spherical-harmonic averages over all those bonds. FCC: 0.575, random: ~0.
double global_q6(const Particles& p, const PackingBox& box, const PackingRegion& region, double cutoff = 1.3);

/// Solid area fraction on planes parallel to the walls at distance k * step
/// from the wall (k = 0 .. count-1), counting spheres with centre z in
/// [z_min, z_max], both walls averaged: the layering profile phi(x).
std::vector<double> wall_profile(const Particles& p, const PackingBox& box, double z_min, double z_max,
                                 double step = 0.05, int count = 80);

}  // namespace granflow
