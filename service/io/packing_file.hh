// Packing files: the initial particles of a scene read from a DEM packing.
// Two text formats, told apart by the first line that is not blank or a comment:
//  - a LAMMPS text dump (`ITEM: TIMESTEP`, `ITEM: NUMBER OF ATOMS`,
//    `ITEM: BOX BOUNDS`, `ITEM: ATOMS <columns>`); the columns are found by
//    name: x y z (or xs ys zs, scaled by the box bounds; or xu yu zu), radius or
//    diameter, optional id. The first snapshot is read.
//  - plain `x y z diameter`, one particle a line; `#` starts a comment.
// Ids come from the id column when present, else the particle's order (0, 1, ...).
// Every particle is checked against the container: its centre must be inside
// (0 <= x <= width, 0 <= z <= height; y is periodic and wrapped into
// [0, depth)) and it may cut a wall (x = 0, x = width) or the base (z = 0) by
// at most kWallTolerance. Any problem is a DataError (exit 65) naming the file
// and the line; nothing is clipped or dropped.
#pragma once

#include <istream>
#include <string>

#include "model/discrete/particles.hh"

namespace granflow {

/// The container a packing must fit, d.
struct PackingContainer {
  double width = 40.0;   ///< x extent, wall to wall, d
  double depth = 8.0;    ///< periodic y extent, d
  double height = 70.0;  ///< z extent, d (no centre above it)
};

/// Largest allowed cut of a sphere into a wall or the base, d.
constexpr double kWallTolerance = 0.05;

/// Reads the packing file `path`. Throws DataError (unreadable or malformed
/// file, a particle outside the container or cutting a wall).
Particles read_packing_file(const std::string& path, const PackingContainer& container);

/// As read_packing_file, from a stream; `source` names it in messages.
Particles parse_packing(std::istream& in, const std::string& source, const PackingContainer& container);

}  // namespace granflow
