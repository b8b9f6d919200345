// ContinuumState: every field the continuum solver advances, plus its clocks
// and the applied boundary state. Node fields are indexed by Grid::node(),
// cell fields by Grid::cell() (grid.hh).
#pragma once

#include <cstdint>
#include <vector>

#include "model/clamp_tally.hh"
#include "model/grid.hh"

namespace granflow {

struct ContinuumState {
  ContinuumState() = default;
  explicit ContinuumState(const Grid& g)
      : velocity(3 * g.nodes(), 0.0),
        node_mass(g.nodes(), 0.0),
        force(3 * g.nodes(), 0.0),
        stress(6 * g.cells(), 0.0),
        viscous_stress(6 * g.cells(), 0.0),
        phi(g.cells(), 0.0),
        level_set(g.cells(), 0.0),
        fill(g.cells(), 0.0),
        fluidity(g.cells(), 0.0) {}

  // --- nodes ---
  std::vector<double> velocity;   ///< u, 3 per node (x, y, z), sqrt(g d)
  std::vector<double> node_mass;  ///< lumped mass, m (sum of 1/8 of each touching cell's mass)
  std::vector<double> force;      ///< scratch: net force of the current step, 3 per node, m g

  // --- cells ---
  /// Cauchy stress, tensile positive, 6 per cell in the session order xx yy zz yz xz xy, m g / d^2.
  std::vector<double> stress;
  /// Viscous stress of the elastic damping (same layout as stress), m g / d^2.
  std::vector<double> viscous_stress;
  std::vector<double> phi;        ///< packing fraction of the material in the cell
  std::vector<double> level_set;  ///< signed distance to the free surface, d, negative in material
  std::vector<double> fill;       ///< fraction of the cell volume holding material, 0..1
  /// Granular fluidity g = gamma_dot_p / mu of the nonlocal rheology, 1/tau
  /// (fluidity.hh); 0 outside the material and with the local rheology. The
  /// warm start of the next step's solve.
  std::vector<double> fluidity;

  // --- clocks and boundary state ---
  double time = 0.0;          ///< simulated time, tau
  long step = 0;              ///< continuum steps taken since t = 0
  double dt = 0.0;            ///< size of the next step, tau
  bool orifice_open = false;  ///< slot orifice open
  double orifice_width = 0.0; ///< d
  double push_speed = 0.0;    ///< plate speed, d / tau, positive up
  double plate_height = 0.0;  ///< plate top z_p, d
  double discharged_mass = 0.0;  ///< mass that has left through the orifice, m
  PhiClampTally phi_clamps;      ///< what the phi bounds changed since t = 0 (clamp_tally.hh)
};

}  // namespace granflow
