// ModelState: everything the model carries from one step to the next, so a run
// captured at a step boundary and restored into a fresh model continues with
// the same bits as the uninterrupted run (same build). Written to and read
// from checkpoint files by service/io/checkpoint_file (docs/checkpoint.md).
//
// What is NOT here, and why: the scene (the checkpoint file stores it as
// text), wall-clock phase timings (not model state), per-step scratch
// (hourglass deltas, cell-centre velocities of the step, the relaxation's
// displacements, the particles' active flags and interpolated displacements,
// the cell strain of an interval, the deposited solid fraction): each is
// rewritten before it is read within a step. The relaxation's pair list is
// not here either: it is rebuilt when it does not match the particles, and
// the sums over it do not depend on when it was built (pair_list.hh). When the model grows a member that lives across
// steps, it must be added here, to capture()/restore() and to the file.
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "model/continuum/continuum_state.hh"
#include "model/discrete/particles.hh"

namespace granflow {

/// The continuum solver's state: its ContinuumState (fields, clocks, boundary
/// state) and the members of ContinuumSolver that outlive a step.
struct ContinuumSolverState {
  ContinuumState fields;
  /// Per cell: fraction inside the pushed plate at plate_height (derived from
  /// it, kept so a restore needs no recomputation), 0..1.
  std::vector<double> plate_solid_fraction;
  double wave_speed = 0;  ///< c_p of the last time-step update, d / tau
};

/// The discrete phase of the coupled model (CoupledModel's members).
struct DiscreteState {
  Particles particles;                 ///< in storage order (the order the relaxation and removal see)
  std::vector<double> fall_speed;      ///< per particle: downward speed of a free fall above the surface, d / tau
  std::vector<double> displacement;    ///< accumulated sum of u dt per node since the last discrete step, 3 per node, d
  std::vector<double> unrelaxed_strain;  ///< per cell: strain accumulated since the cell was last relaxed (sum of |sym grad D| per interval)
  long steps_since_discrete = 0;       ///< continuum steps since the last discrete step
  double time_of_discrete = 0;         ///< sim time of the last discrete step, tau
  double max_node_displacement = 0;    ///< largest |displacement| at a node with mass, d
  long discrete_steps = 0;             ///< discrete steps since t = 0
  std::int64_t initial_count = 0;      ///< particles at t = 0
  long discharged = 0;                 ///< particles out through the orifice since t = 0
  std::vector<std::pair<double, long>> discharge_record;  ///< (time tau, cumulative discharged) per removing step
  double max_overlap = 0;              ///< of the particles after the last discrete step, d
  std::int64_t last_active = 0;        ///< particles moved at the last discrete step
  std::uint64_t recycle_state = 0;     ///< splitmix64 state of the recycling positions
  std::int64_t next_id = 0;            ///< id the next recycled particle gets
  ParticleClampTally particle_clamps;  ///< advections stopped at a wall since t = 0
};

/// The whole model: the continuum, and the discrete phase for coupled runs.
struct ModelState {
  ContinuumSolverState continuum;
  std::optional<DiscreteState> discrete;  ///< empty for the continuum alone
};

}  // namespace granflow
