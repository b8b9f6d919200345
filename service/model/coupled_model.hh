// CoupledModel: granflow's coupled continuum/discrete model (DESIGN.md §3).
// The continuum (ContinuumSolver) steps; the displacement it makes (sum of
// u dt at the nodes) accumulates, and at each discrete step the particles
//   1. advect: each moves by the accumulated displacement interpolated to it,
//      stopped at the walls, the closed base and the plate; a particle above
//      the material falls under gravity until it lands on the particles the
//      continuum carries (free_fall.hh);
//   2. relax: overlaps are pushed apart (OverlapRelaxation);
//   3. deposit: those that fell through the open slot (centre below the base)
//      are removed and counted (or recycled onto the free surface); the
//      volume of the rest gives phi on the grid (deposition.hh), fed back to
//      the continuum's density and yield, and the level set is nudged toward
//      the smoothed pile surface.
// The step is due when the deformation can have created overlap
// (discrete.max_strain_overlap, cell_strain.hh), not when something merely
// moved. With discrete.skip_rest only particles in strained cells (and one
// cell around them) are relaxed, and particles at rest are not advected.
#pragma once

#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "model/continuum/continuum_solver.hh"
#include "model/discrete/deposition.hh"
#include "model/discrete/discrete_params.hh"
#include "model/discrete/free_fall.hh"
#include "model/model_state.hh"
#include "model/discrete/overlap_relaxation.hh"
#include "model/discrete/particles.hh"
#include "model/worker_pool.hh"

namespace granflow {

class CoupledModel {
 public:
  /// The scene's continuum and the given particles (a static packing, in the
  /// container frame), with the scene's [discrete] parameters. Throws
  /// ConfigError for a scene the model cannot run.
  CoupledModel(const Scene& scene, Particles particles);

  /// Before t = 0: phi from the particles, the surface on the pile, then the
  /// continuum's static equilibrium (ContinuumSolver::relax_to_equilibrium).
  EquilibriumReport relax_to_equilibrium();

  /// One continuum step (at most up to time `until`), then a discrete step when due.
  void step(double until = std::numeric_limits<double>::infinity());
  /// Steps until time() == t.
  void advance_to(double t);
  /// A discrete step now, whatever the interval.
  void discrete_step();
  /// Threads of the discrete step (>= 1; 1 by default); the results do not depend on it.
  void set_threads(int threads);

  // --- boundary commands ---
  void set_orifice_open(bool open) { continuum_.set_orifice_open(open); }
  void set_push_speed(double speed) { continuum_.set_push_speed(speed); }

  // --- state ---
  const ContinuumSolver& continuum() const { return continuum_; }
  ContinuumSolver& continuum() { return continuum_; }
  const Particles& particles() const { return particles_; }
  double time() const { return continuum_.time(); }
  long discrete_steps() const { return discrete_steps_; }
  size_t particles_initial() const { return initial_count_; }
  long discharged() const { return discharged_; }  ///< particles that left through the orifice
  /// (time, cumulative discharged count) at each discrete step that removed any.
  const std::vector<std::pair<double, long>>& discharge_record() const { return discharge_record_; }
  /// Largest overlap of the particles after the last discrete step, d (its
  /// relaxation, the discharge, the recycling). Measured when first asked after
  /// that step: the relaxation leaves out its measuring pass, which most runs
  /// never read. Not thread-safe despite const (it measures with relaxation_),
  /// nor is capture(), which calls it: call them from the stepping thread.
  double max_overlap() const;
  /// Particles relaxed at the last discrete step (the rest only advected or left alone).
  size_t last_active() const { return last_active_; }
  /// What the bounds changed since t = 0: the continuum's phi clamps and the
  /// particles stopped at walls (clamp_tally.hh).
  ClampTally clamps() const { return {continuum_.state().phi_clamps, particle_clamps_}; }
  // --- checkpoints (model_state.hh) ---
  /// The continuum's and the discrete phase's state, at a step boundary.
  ModelState capture() const;
  /// Continues from `state` (captured from a model of the same scene); its
  /// particles replace the current ones. Throws DataError for arrays that do
  /// not match the scene's grid, or a state without a discrete phase.
  void restore(const ModelState& state);

  /// Continuum and discrete phases, seconds.
  const PhaseTimings& discrete_timings() const { return timings_; }

 private:
  /// Wall geometry for the relaxation from the continuum's boundary state.
  WallGeometry walls() const;
  /// Flags the particles to relax (active_): in cells whose unrelaxed strain
  /// exceeds the tolerance and the cells around them; resets those cells.
  void choose_relaxed();
  /// Moves the particles by the accumulated displacement, stopped at walls
  /// (with skip_rest: the relaxed ones and those not at rest). The
  /// interpolations, the detachment check and the carried particles' moves run
  /// on the pool by blocks of kAdvectBlock particles.
  void advect();
  /// What move_inside() changed: the correction |dx| + |dz| (0: none), d, and whether z was stopped.
  struct Placement {
    double push;
    bool z_stopped;
  };
  /// Puts particle p at (x, y, z) stopped at the side walls, the closed base
  /// and the plate, y wrapped. Writes particle p only (threads may place
  /// different particles at once); the caller counts the correction (count_push()).
  Placement move_inside(size_t p, double x, double y, double z, const WallGeometry& w);
  /// Adds a correction of move_inside() (d; 0: none) to particle_clamps_.
  void count_push(double push);
  /// Removes (or recycles) particles whose centre fell below the base.
  void remove_discharged();
  /// Puts particle n back on the free surface at a pseudo-random x.
  void recycle(size_t n);
  /// Lowest height, d, at which particle n at (x, y) rests on the pile (the
  /// particles below the continuum's surface there) without touching it.
  double landing_height(size_t n, double x, double y) const;
  /// Largest overlap, d, particle n centred at (x, y, z) would have with
  /// another particle (0: it touches none).
  double largest_overlap(size_t n, double x, double y, double z) const;
  /// Deposits phi and feeds it to the continuum (and the surface nudge).
  void deposit(double nudge);

  Scene scene_;
  DiscreteParams discrete_;
  ContinuumSolver continuum_;
  Particles particles_;
  mutable OverlapRelaxation relaxation_;  ///< mutable: max_overlap() measures with it on demand
  LandingSurface landing_;             ///< the carried particles falling ones land on (rebuilt when any falls)
  std::unique_ptr<WorkerPool> pool_;   ///< the discrete step's threads (null: the caller's only)
  PhaseTimings timings_;
  int phase_advect_, phase_relax_, phase_deposit_;

  std::vector<double> displacement_;   ///< accumulated sum of u dt per node, 3 per node, d
  std::vector<double> unrelaxed_strain_;  ///< per cell: strain accumulated since last relaxed
  std::vector<double> strain_;         ///< per cell: |sym grad D| of this interval (scratch)
  std::vector<std::uint8_t> relax_cell_;  ///< per cell: its particles are relaxed (scratch)
  std::vector<std::uint8_t> active_;   ///< per particle: relaxed at this discrete step
  double diameter_max_ = 1.0;          ///< largest particle diameter at t = 0, d
  std::vector<double> solid_;          ///< deposited solid fraction per cell
  ParticleVectors moved_;              ///< interpolated displacement per particle, d
  std::vector<std::uint8_t> carried_;  ///< per particle: moved by the continuum at this discrete step (scratch)
  std::vector<size_t> falling_;        ///< particles above the material at this discrete step (scratch)
  std::vector<std::vector<double>> block_pushes_;  ///< per block of particles: advect()'s corrections, d, in particle order (scratch)
  static constexpr size_t kAdvectBlock = 512;      ///< particles per block of advect() on the pool
  std::vector<double> fall_speed_;     ///< per particle: downward speed of a free fall above the surface, d / tau (0: carried by the continuum)
  long steps_since_discrete_ = 0;
  double time_of_discrete_ = 0.0;      ///< tau
  double max_node_displacement_ = 0.0; ///< d
  long discrete_steps_ = 0;
  size_t initial_count_ = 0;
  long discharged_ = 0;
  std::vector<std::pair<double, long>> discharge_record_;
  mutable double max_overlap_ = 0.0;   ///< d, valid when max_overlap_known_
  mutable bool max_overlap_known_ = true;
  size_t last_active_ = 0;
  std::uint64_t recycle_state_;        ///< PRNG state of the recycling positions
  std::int64_t next_id_ = 0;
  ParticleClampTally particle_clamps_;  ///< advections stopped at a wall since t = 0
};

}  // namespace granflow
