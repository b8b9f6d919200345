// ContinuumSolver: the elastoplastic continuum half of granflow's model
// (DESIGN.md §3) on a Wilkins-layout staggered grid (velocity at nodes, stress,
// phi and level set at cell centres; see grid.hh).
//
//   rho (du/dt + u.grad u) = div sigma + rho g                       (nodes)
//   dsigma/dt + u.grad sigma - (W sigma - sigma W) = lambda tr(D) I + 2 G D,
//   then Drucker-Prager radial return with mu_y(phi)                 (cells)
//
// One step(): apply boundary commands, momentum (velocity from the old stress),
// wall constraints, stress (from the new velocity), transport (phi and level
// set), checks; each a named, timed phase.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "model/continuum/boundaries.hh"
#include "model/continuum/continuum_state.hh"
#include "model/continuum/discrete_operators.hh"
#include "model/continuum/fluidity.hh"
#include "model/grid.hh"
#include "model/model_state.hh"
#include "model/phase_timer.hh"
#include "model/scene.hh"
#include "model/worker_pool.hh"
#include "model/continuum/stress_update.hh"
#include "model/continuum/transport.hh"
#include "model/continuum/yield_law.hh"

namespace granflow {

/// Outcome of the initial static-equilibrium relaxation.
struct EquilibriumReport {
  long steps = 0;          ///< damped steps taken
  double residual = 0.0;   ///< final bulk |div sigma + rho g| / (rho g), largest over bulk nodes
  bool converged = false;  ///< residual below the scene's tolerance
};

class ContinuumSolver {
 public:
  /// Builds the grid and the initial material (zero velocity, zero stress) of
  /// `scene`. Throws ConfigError for a scene the model cannot represent.
  explicit ContinuumSolver(const Scene& scene);
  ContinuumSolver(const ContinuumSolver&) = delete;
  ContinuumSolver& operator=(const ContinuumSolver&) = delete;

  /// Before t = 0: damped dynamic relaxation with the material frozen in place
  /// (no advection, level set and phi fixed) until the bulk residual is under
  /// numerics.relax_tolerance. Leaves zero velocity. Throws NumericalError if it
  /// does not converge within numerics.relax_max_steps.
  EquilibriumReport relax_to_equilibrium();

  /// One continuum step of size dt() (recomputed from the CFL limits each step
  /// unless numerics.dt forces it), shortened so as not to pass time `until`.
  /// Throws NumericalError on a non-finite value or an instability detected in
  /// the solution (message names step, time, cell).
  void step(double until = std::numeric_limits<double>::infinity());

  /// Steps until time() == t: the last steps are shortened to land on it.
  void advance_to(double t);

  /// Grids smaller than this run the continuum's loops on the calling thread
  /// even with a pool: the hand-off costs what the loops save. How much it
  /// costs depends on the machine: on this project's 2-core VM, silo_seed's
  /// continuum alone (1,680 cells, 20 tau) took 0.25 s on 2 threads against
  /// 0.33 s on one at one time, and 0.41 s at another, when a cache line took
  /// 330 ns to go from one core to the other and back; with a session
  /// writer's thread beside the two, pushing the loops to the pool made
  /// push_seed slower even where a timed choice picked it. At 42,000 cells
  /// every phase gained at the slow time (velocity 0.218 -> 0.177 s, stress
  /// 0.553 -> 0.344 s; docs/benchmarks.md, session 10).
  static constexpr size_t kMinCellsForPool = 16384;
  /// The threads of the continuum's loops over cells and nodes of grids with
  /// at least min_cells cells: null runs them on the calling thread. Not
  /// owned; the bits of every result are the same for any pool (each cell or
  /// node computes alone, blocks fixed by the grid).
  void set_pool(WorkerPool* pool, size_t min_cells = kMinCellsForPool) {
    pool_ = grid_.cells() >= min_cells ? pool : nullptr;
  }

  // --- boundary commands (take effect at the next step) ---
  void set_orifice_open(bool open);
  void set_orifice_width(double width);  ///< d; > 0
  void set_push_speed(double speed);     ///< d / tau, positive up
  bool orifice_open() const;
  double push_speed() const;
  double plate_height() const;  ///< current plate top, d

  // --- state ---
  const Scene& scene() const { return scene_; }
  const Grid& grid() const { return grid_; }
  double time() const;
  long steps() const;
  double dt() const;  ///< the step size the next step() will use, tau
  double wave_speed() const;  ///< c_p = sqrt((K + 4G/3) / rho_min), d / tau
  const PhaseTimings& timings() const { return timings_; }
  /// Iterations and residual of the last fluidity solve (nonlocal rheology).
  const FluiditySolveReport& fluidity_report() const { return fluidity_report_; }

  // --- fields at cell centres, flat x fastest then y then z (grid.hh) ---
  const std::vector<double>& phi() const;        ///< packing fraction
  const std::vector<double>& stress() const;     ///< 6 per cell: xx yy zz yz xz xy, Cauchy, tensile positive, m g / d^2
  const std::vector<double>& level_set() const;  ///< signed distance to the free surface, d, negative inside
  /// Velocity at cell centres (mean of the cell's corner nodes), 3 per cell, sqrt(g d).
  std::vector<double> cell_velocity() const;
  const std::vector<double>& node_velocity() const;  ///< 3 per node, sqrt(g d)
  /// Fraction of each cell's volume filled with material (from the level set), 0..1.
  const std::vector<double>& fill() const;
  /// Fraction of each cell's volume inside the pushed plate at its current height, 0..1 (0 everywhere without a plate).
  const std::vector<double>& plate_solid_fraction() const { return solid_fraction_; }
  /// Total material mass in the grid, m (sum of rho_s phi fill V).
  double total_mass() const;
  /// Mass that has left through the orifice since t = 0, m.
  double discharged_mass() const;

  // --- coupling to the particles ---
  /// Feeds the particles' deposited solid fraction (solid volume / cell volume,
  /// per cell) back: phi = solid / fill, at most the densest packing; solid
  /// deposited in empty cells above the surface counts in the first cell below
  /// that holds material. Empty cells keep their phi.
  void set_packing_fraction(const std::vector<double>& solid_fraction);
  /// Moves the level set the fraction `weight` (0..1) toward the smoothed
  /// surface of the particle pile: the contour where the deposited solid
  /// fraction is half `reference_phi` (the bulk packing fraction).
  void nudge_surface(const std::vector<double>& solid_fraction, double reference_phi, double weight);

  // --- checkpoints (model_state.hh) ---
  /// Everything this solver carries from one step to the next.
  ContinuumSolverState capture() const;
  /// Continues from `state` (captured from a solver of the same scene). Throws
  /// DataError naming the array whose size does not match this grid.
  void restore(const ContinuumSolverState& state);

  /// Direct access for tests and for the coupling to particles.
  ContinuumState& state() { return state_; }
  const ContinuumState& state() const { return state_; }

  // --- the phases of step(), public so tests can drive one alone ---
  /// Node masses, internal + gravity forces, velocity from the old stress
  /// (with upwind convection unless `frozen`).
  void update_velocity(bool frozen);
  /// Wall, base and plate constraints, hourglass damping of the free nodes,
  /// velocity extended to empty nodes.
  void apply_constraints();
  /// Stress from the new velocity: objective rotation, elastic increment,
  /// upwind convection (unless `frozen`), then the plastic update of the
  /// rheology (radial return, or the nonlocal fluidity solve and the scaling
  /// p / (p + G dt g)). The three parts below in order.
  void update_stress(bool frozen);
  /// Elastic trial stress of every cell carrying stress, and
  /// with the nonlocal rheology the local fluidity and 1/xi^2 of each cell.
  void trial_stress(bool frozen);
  /// Nonlocal rheology: the fluidity g from (1 - xi^2 lap) g = g_loc over
  /// the cells carrying stress (fluidity.hh); nothing with the local rheology.
  void update_fluidity();
  /// Plastic update of the trial stresses and the elastic-damping stress.
  void plastic_update();
  /// phi (continuity) and level set advected, level set reinitialised every
  /// numerics.reinit_every steps, fill recomputed. Uses the cell-centre
  /// velocities of the last update_stress(false) (the velocity does not change
  /// between the two phases).
  void transport();
  /// Non-finite values or runaway velocity: throws NumericalError.
  void check_solution() const;
  /// Recomputes dt from the CFL limits (or the forced value numerics.dt).
  void update_time_step();
  /// Largest bulk |f_int + m g| / (m g) over unconstrained nodes whose cells are
  /// all full of connected material (the equilibrium residual), from the forces
  /// of the last update_velocity().
  double bulk_residual() const;

 private:
  /// The fast pass of check_solution(): every velocity, stress, phi and level
  /// set value finite and no node faster than the limit.
  bool solution_looks_sound() const;
  /// Cell c carries stress: holds material that is connected (phi >= phi_sep).
  bool carries_stress(size_t c) const;
  /// stress_cell_ from the current fill and phi (they hold still from the
  /// velocity phase to the end of the stress phase).
  void mark_stress_cells();
  /// dt from the CFL limits, or numerics.dt when `forced`.
  void update_time_step(bool forced);
  /// Fill of every cell from the level set and the plate (solid_fraction_).
  void recompute_fill();
  /// solid_fraction_ for the current plate height.
  void update_solid_fraction();
  void compute_node_mass();
  /// Removes a fraction (numerics.hourglass per 0.5 h / c_p of time) of each free node's velocity that
  /// departs from the linear field of its cells (mass-weighted): the spurious
  /// zero-strain modes of the Wilkins layout. Linear fields (rigid motion,
  /// uniform strain rate) are untouched; wall nodes are left to their constraint.
  /// Uses the node masses and cell shares compute_node_mass() left.
  void damp_hourglass();

  /// task(first, end) over the cells, blocks of kCellBlock cells, on pool_ or
  /// this thread (for_ranges_inline: every loop given to it writes each
  /// index's own outputs only, so the bits do not depend on the blocks).
  template <class Task>
  void for_cell_blocks(const Task& task) const;
  /// task(k_first, k_end) over rows k of `rows` rows of `row_size` items each
  /// (the cell rows: nz of nx; the node rows: nz + 1 of nx + 1; plane grids),
  /// about kCellBlock items per block (for_row_ranges).
  template <class Task>
  void for_row_blocks(int rows, size_t row_size, const Task& task) const;

  Scene scene_;
  Grid grid_;
  WorkerPool* pool_ = nullptr;  ///< threads of the loops over cells and nodes (null: this thread)
  ElasticModuli moduli_;
  YieldLaw yield_;
  Boundaries boundaries_;
  ContinuumState state_;
  PhaseTimings timings_;
  mutable std::vector<double> residual_scratch_;  ///< bulk_residual's largest per block of node rows
  std::vector<double> solid_fraction_;  ///< per cell, inside the plate
  std::vector<double> cell_velocity_;  ///< cell-centre velocity of this step, 3 per cell (update_stress)
  std::vector<char> stress_cell_;      ///< per cell: carries_stress(c), refreshed by mark_stress_cells()
  FluiditySolver fluidity_solver_;     ///< the nonlocal solve and its scratch
  // Scratch of the phases, kept so a step allocates nothing:
  std::vector<double> cell_share_;         ///< 1/8 of each cell's mass, m (compute_node_mass)
  std::vector<PlaneForceTerms> force_terms_;  ///< per cell, its internal force terms (update_velocity, ny = 1)
  std::vector<double> convection_;         ///< (u.grad)u, 3 per node (update_velocity)
  std::vector<double> hourglass_scratch_;  ///< hourglass defect times mass: 3 per cell (its mode, ny = 1) or per node
  std::vector<char> has_mass_, next_has_mass_;  ///< per node: holds mass or a velocity extended into it
  std::vector<double> stress_before_advection_;  ///< advect_upwind's old stress, 6 per cell
  std::vector<double> level_set_before_, fill_before_, plate_before_;  ///< per cell, before transport()
  PhiTransportScratch phi_scratch_;
  bool nonlocal_ = false;              ///< material.rheology == "nonlocal"
  /// dilatancy.enabled, off while relax_to_equilibrium holds phi frozen (a volume
  /// change that cannot happen would pump the pressure of every creeping cell).
  bool dilatancy_ = false;
  // Scratch of one stress update, per cell (trial_stress -> plastic_update):
  std::vector<SymTensor> rotated_;  ///< old stress after the objective rotation, m g / d^2
  std::vector<SymTensor> trial_;    ///< elastic trial stress, m g / d^2
  std::vector<double> trial_rate_;     ///< shear rate gamma_dot of the cell's L, 1/tau (the mu(I) local law; else 0)
  std::vector<char> trial_material_;   ///< carries stress with trial p > 0 (nonlocal: the fluidity domain)
  /// A cell and its (i, j, k).
  struct CellAt {
    size_t c;
    int i, j, k;
  };
  std::vector<CellAt> cell_list_;      ///< cells listed by a loop, each block of for_cell_blocks in its own slots
  std::vector<DoublePair> rotation_pairs_;  ///< Q (9) and D (6) of pairs of cells, 15 per pair (trial_stress)
  std::vector<double> g_loc_;          ///< local fluidity, 1/tau (nonlocal)
  std::vector<double> inv_xi2_;        ///< 1 / xi^2, 1/d^2 (nonlocal)
  FluiditySolveReport fluidity_report_;  ///< the last fluidity solve
  double wave_speed_ = 0;  ///< c_p of the last update_time_step()
  double mass_floor_ = 0;  ///< node mass below which a node is empty, m
  int phase_commands_, phase_velocity_, phase_constraints_, phase_stress_, phase_fluidity_, phase_transport_,
      phase_checks_;
};

}  // namespace granflow
