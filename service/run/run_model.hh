// RunModel: what `granflow run` steps, one interface over the two models: the
// continuum alone (ContinuumSolver, scene.discrete.enabled = false) or the
// coupled continuum/discrete model (CoupledModel, the default). The runner's
// loop, recording and summary see only this, so there is one code path.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "io/session_writer.hh"
#include "model/continuum/continuum_solver.hh"
#include "model/model_state.hh"
#include "model/discrete/particles.hh"
#include "model/scene.hh"

namespace granflow {

class CoupledModel;

class RunModel {
 public:
  /// The continuum alone.
  explicit RunModel(const Scene& scene);
  /// The coupled model from the initial `particles` (a static packing).
  RunModel(const Scene& scene, Particles particles);
  ~RunModel();
  RunModel(const RunModel&) = delete;
  RunModel& operator=(const RunModel&) = delete;

  /// Static equilibrium before t = 0 (for the coupled model phi and the
  /// surface come from the particles first).
  EquilibriumReport relax_to_equilibrium();
  /// Steps until time() == t, tau (the last steps shortened to land on t),
  /// calling `after_step` (if any) after every step: the checkpoint hook, which
  /// sees the model at a step boundary without changing the steps taken.
  void advance_to(double t, const std::function<void()>& after_step = {});
  /// One continuum step (and the discrete step due with it), of the solver's dt.
  void step();

  /// Everything the model carries from one step to the next (checkpoints).
  ModelState capture() const;
  /// Continues from `state`, captured from a model of the same scene and kind.
  /// Throws DataError when it does not fit (grid sizes, coupled or not).
  void restore(const ModelState& state);

  /// Threads of the model's loops (>= 1); the results have the same bits for any count.
  void set_threads(int threads);

  // --- boundary commands (take effect at the next step) ---
  void set_orifice_open(bool open);
  void set_orifice_width(double width);  ///< d; > 0
  void set_push_speed(double speed);     ///< sqrt(g d), + is up

  bool coupled() const { return coupled_ != nullptr; }
  const ContinuumSolver& continuum() const;
  double time() const { return continuum().time(); }

  // --- the particles (coupled runs; empty / 0 for the continuum alone) ---
  /// The particles now; nullptr for the continuum alone.
  const Particles* particles() const;
  long particles_initial() const;  ///< count at t = 0
  long particles_in() const;       ///< count in the container now
  long discharged() const;         ///< cumulative count out through the orifice
  long discrete_steps() const;     ///< discrete steps since t = 0
  double max_overlap() const;      ///< largest overlap of the particles after the last discrete step, d
  /// What the model's bounds changed since t = 0 (model/clamp_tally.hh; the
  /// particles' part is zero for the continuum alone).
  ClampTally clamps() const;

  /// Wall seconds per named phase: the continuum's, then the discrete ones
  /// (advect, relax, deposit) for the coupled model.
  std::vector<std::pair<std::string, double>> phases() const;

  /// Mean phi over the cells full of material (fill >= 1); NaN if there are none.
  double phi_mean() const;

  /// The fields of the current step as the session file and the FieldFrame
  /// carry them (docs/session.md); the cell-centre velocity is computed into
  /// `velocity` (reused between calls), which the view points into. Cells
  /// holding no material (fill 0) read phi 0 and velocity 0 (their stress is
  /// 0 already): the model keeps a phi there for when the material returns,
  /// and extends the velocity two node layers past the surface for the level
  /// set, neither of which is material to show. `solid` is the fraction of
  /// each cell inside the pushed plate; a cell wholly inside (solid 1) reads
  /// phi, velocity and stress 0. The view's phi, stress and solid point into
  /// this model's buffers, valid until the next frame().
  FrameView frame(std::vector<double>& velocity) const;

 private:
  ContinuumSolver& solver();

  std::unique_ptr<WorkerPool> pool_;            ///< the continuum's threads when it runs alone (null: one)
  std::unique_ptr<ContinuumSolver> continuum_;  ///< the continuum alone, or null
  std::unique_ptr<CoupledModel> coupled_;       ///< the coupled model, or null
  mutable std::vector<double> frame_phi_;       ///< frame(): phi with the empty cells at 0
  mutable std::vector<double> frame_stress_;    ///< frame(): stress with the plate's cells at 0
};

/// The model the scene asks for: coupled from its packing (generated, cached,
/// or read from a file), or the continuum alone; logs where the packing comes
/// from on the "io" logger. Shared by `granflow run` and granflowd.
std::unique_ptr<RunModel> make_run_model(const Scene& scene);

/// The model of `scene` continued from `state` (no packing is read, no
/// equilibrium relaxed). Throws DataError when the state does not fit the scene.
std::unique_ptr<RunModel> restore_run_model(const Scene& scene, const ModelState& state);

}  // namespace granflow
