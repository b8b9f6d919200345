#include "cli/run_command.hh"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <exception>
#include <limits>
#include <memory>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/boundary_schedule.hh"
#include "run/checkpoints.hh"
#include "run/logging.hh"
#include "cli/progress.hh"
#include "cli/summary_json.hh"
#include "run/threads_option.hh"
#include "io/live_sidecar.hh"
#include "io/scene_file.hh"
#include "io/session_writer.hh"
#include "io/session_writer_thread.hh"
#include "io/xdmf_sidecar.hh"
#include "run/run_model.hh"
#include "model/errors.hh"

namespace granflow {

namespace {

volatile std::sig_atomic_t g_signal = 0;  // signal that asked the run to stop, 0 if none

/// The first SIGINT/SIGTERM asks the run to stop after the current frame; the
/// handler then steps aside, so a second one ends the process at once.
void on_signal(int sig) {
  g_signal = sig;
  std::signal(sig, SIG_DFL);
}

/// Wall seconds since construction.
class Stopwatch {
 public:
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_ = Clock::now();
};

void record_frame(SessionWriterThread& writer, const RunModel& model) {
  std::vector<double> velocity;
  writer.append(model.frame(velocity));
  logger("io")->debug("frame {} at t = {:.6g} tau (step {})", writer.frames_queued() - 1, model.time(),
                      model.continuum().steps());
}

void record_particles(SessionWriterThread& writer, const RunModel& model) {
  writer.append_particles(model.time(), model.continuum().steps(), *model.particles());
  logger("io")->debug("particle snapshot {} at t = {:.6g} tau ({} particles)", writer.snapshots_queued() - 1,
                      model.time(), model.particles_in());
}

std::string phases_text(const std::vector<std::pair<std::string, double>>& phases) {
  std::string out;
  for (const auto& [name, seconds] : phases) out += fmt::format("{}{} {:.3g} s", out.empty() ? "" : ", ", name, seconds);
  return out.empty() ? "none" : out;
}

/// "12345 in, 678 out" for the progress output of a coupled run; "" otherwise.
std::string particle_counts(const RunModel& model) {
  return model.coupled() ? fmt::format("{} in, {} out", model.particles_in(), model.discharged()) : std::string();
}

/// The stepping part of a run, from the model's construction (or restore) on; fills `summary`.
void run_model(const RunOptions& o, const Scene& scene, RunSummary& summary, std::unique_ptr<RunModel>& model,
               std::unique_ptr<SessionWriterThread>& writer) {
  auto log = logger("model");
  const bool fresh = !model;  // else restored from a checkpoint, already at its equilibrium
  if (fresh) model = make_run_model(scene);
  model->set_threads(o.threads);  // the initial equilibrium runs on the threads too
  if (fresh) {
    const Grid& g = model->continuum().grid();
    log->info("grid {} x {} x {} cells, h = {:g} d, hy = {:g} d; c_p = {:.4g} d/tau, dt = {:.4g} tau", g.nx, g.ny,
              g.nz, g.h, g.hy, model->continuum().wave_speed(), model->continuum().dt());
    const Stopwatch relax_clock;
    const EquilibriumReport relax = model->relax_to_equilibrium();
    summary.relax_steps = relax.steps;
    summary.relax_residual = relax.residual;
    summary.relax_converged = relax.converged;
    log->info("initial equilibrium: {} relaxation steps, bulk residual {:.3g} ({}), {:.3g} s", relax.steps,
              relax.residual, relax.converged ? "converged" : "NOT converged", relax_clock.seconds());
  }
  const ContinuumSolver& solver = model->continuum();
  const Grid& g = solver.grid();
  const double start = model->time();  // 0, or the restored checkpoint's time
  if (o.duration < start - 1e-12 * std::max(1.0, start))
    logger("cli")->warn("--duration {:g} tau is before the checkpoint's time {:.6g} tau: nothing to run", o.duration,
                        start);

  BoundarySchedule schedule;
  if (!o.schedule.empty()) {
    schedule = BoundarySchedule::read(o.schedule);
    schedule.skip_before(start);
    logger("cli")->info("schedule {}: {} commands", o.schedule, schedule.commands().size());
    schedule.apply_due(start, *model);
  }
  std::unique_ptr<Checkpointer> checkpoints;
  std::function<void()> after_step;
  if (o.checkpoint_every > 0) {
    checkpoints = std::make_unique<Checkpointer>(o.checkpoint_every, o.checkpoint_dir, scene_to_toml(scene), start);
    after_step = [&] { checkpoints->after_step(*model); };
    logger("io")->info("checkpoints every {:g} tau into {}/ (and one at the end)", o.checkpoint_every,
                       o.checkpoint_dir);
  }

  // Particle snapshots: coupled runs that record a session, every --particles-every.
  double snapshot_every = o.particles_every;
  if (snapshot_every > 0 && (!model->coupled() || o.out.empty())) {
    logger("cli")->warn("--particles-every ignored: {}", model->coupled() ? "no --out session" : "no particles "
                                                                                                 "(discrete.enabled = false)");
    snapshot_every = 0;
  }
  if (!o.out.empty()) {
    ParticleRecording recording;
    if (model->coupled()) {
      recording.max_particles = std::max(1L, model->particles_initial());  // recycling keeps the count
      recording.box[0] = scene.container.width;
      recording.box[1] = scene.container.depth;
      recording.box[2] = scene.container.height;
      if (const char* user = std::getenv("USER"); user && *user) recording.author = user;
      recording.creator_version = GRANFLOW_VERSION;
    }
    // Written on a thread of its own, with its ParaView sidecar: the frames'
    // compression and the sidecar's datasets overlap with the stepping.
    const ParticleRecording* particles = model->coupled() ? &recording : nullptr;
    writer = std::make_unique<SessionWriterThread>(
        std::make_unique<SessionWriter>(o.out, g, scene_to_toml(scene), particles),
        session_sidecar_layout(g, particles));
    logger("io")->info("recording to {} every {:g} tau{}", o.out, o.frame_every,
                       snapshot_every > 0 ? fmt::format(", particles every {:g} tau", snapshot_every) : "");
    record_frame(*writer, *model);
    if (snapshot_every > 0) record_particles(*writer, *model);
  }

  // Frames at k * frame_every and snapshots at s * snapshot_every (both capped at
  // the duration), and the schedule's commands: advance to whichever is next,
  // record (or apply) what is due there. A restored run starts with the first
  // of each after its start time, so it lands on the times the uninterrupted
  // run landed on (and takes the same steps).
  const auto count = [&](double every) {
    return every > 0 ? std::max(0L, static_cast<long>(std::ceil(o.duration / every - 1e-9))) : 0L;
  };
  const long frames = count(o.frame_every), snapshots = count(snapshot_every);
  const auto first_after_start = [&](double every, long n) {
    long k = 1;
    if (start > 0 && every > 0) k = std::max(1L, static_cast<long>(std::floor(start / every)));
    while (k <= n && std::min(k * every, o.duration) <= start + 1e-12 * std::max(1.0, start)) ++k;
    return k;
  };
  constexpr double kNever = std::numeric_limits<double>::infinity();
  const Stopwatch clock;
  Progress progress(Progress::mode_for_stderr(o.quiet), o.duration);
  for (long k = first_after_start(o.frame_every, frames), s = first_after_start(snapshot_every, snapshots);
       k <= frames || s <= snapshots;) {
    const double t_frame = k <= frames ? std::min(k * o.frame_every, o.duration) : kNever;
    const double t_snapshot = s <= snapshots ? std::min(s * snapshot_every, o.duration) : kNever;
    const double t_command = schedule.next_time() < o.duration ? schedule.next_time() : kNever;
    const double t = std::min({t_frame, t_snapshot, t_command});
    model->advance_to(t, after_step);
    if (t_command <= t) schedule.apply_due(t, *model);
    if (t_frame <= t) {
      if (writer) record_frame(*writer, *model);
      ++k;
    }
    if (t_snapshot <= t) {
      record_particles(*writer, *model);
      ++s;
    }
    progress.update(model->time(), clock.seconds(), particle_counts(*model));
    if (g_signal) throw Interrupted(g_signal);
  }
  progress.finish(model->time(), clock.seconds(), particle_counts(*model));
  if (checkpoints) {
    checkpoints->write(*model);
  }
}

}  // namespace

Interrupted::Interrupted(int sig)
    : std::runtime_error(fmt::format("interrupted by signal {} ({})", sig, sig == SIGINT ? "SIGINT" : "SIGTERM")),
      signal(sig) {}

CLI::App* add_run_command(CLI::App& app, RunOptions& o) {
  CLI::App* cmd = app.add_subcommand("run", "Run one scene headless and record it to an HDF5 session file.");
  CLI::Option* scene =
      cmd->add_option("scene", o.scene, "Scene file (TOML, see docs/scene.md); not with --restore")
          ->check(CLI::ExistingFile);
  CLI::Option* restore =
      cmd->add_option("--restore", o.restore,
                      "Continue from this checkpoint (its scene, state, boundary state and counters; "
                      "docs/checkpoint.md) instead of a scene file")
          ->type_name("CKPT.h5")
          ->excludes(scene);
  scene->excludes(restore);
  cmd->add_option("--duration", o.duration, "Sim time to run to, tau (absolute: also after --restore)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--schedule", o.schedule,
                  "Boundary commands at given sim times (TOML [[command]] t, orifice, orifice_width, push_speed; "
                  "docs/cli.md)")
      ->type_name("FILE.toml")
      ->check(CLI::ExistingFile);
  cmd->add_option("--checkpoint-every", o.checkpoint_every,
                  "Write a checkpoint every this much sim time (at the first step boundary past each multiple), "
                  "and one at the end, tau; 0 = none")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--checkpoint-dir", o.checkpoint_dir,
                  "Directory of the checkpoints (checkpoint_step<N>_t<T>.h5), created if missing")
      ->capture_default_str()
      ->type_name("DIR");
  cmd->add_option("--set", o.sets, "Override a scene key, e.g. --set grid.h=1.25 (repeatable)")
      ->type_name("SECTION.KEY=VALUE")
      ->allow_extra_args(false);
  cmd->add_option("--out", o.out, "Session file to record (HDF5, see docs/session.md); none if not given")
      ->type_name("FILE.h5");
  cmd->add_option("--frame-every", o.frame_every, "Sim time between recorded frames, tau")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--particles-every", o.particles_every,
                  "Sim time between particle snapshots in the session (H5MD), tau; 0 = none")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--summary-json", o.summary_json, "Write a JSON summary of the run here")->type_name("FILE");
  add_threads_option(*cmd, o.threads);
  cmd->add_flag("-q,--quiet", o.quiet, "No progress output (and log level warn unless --log-level is given)");
  cmd->add_option("--log-level", o.log_level, "Log level of all subsystems (cli, io, model)")
      ->capture_default_str()
      ->check(CLI::IsMember(log_level_names()))
      ->each([&o](const std::string&) { o.log_level_given = true; });
  cmd->footer(
      "Example:\n  granflow run config/silo_seed.toml --duration 20 --set orifice.width=6.5 --out silo.h5 "
      "--summary-json silo.json\n"
      "  granflow run config/silo_w40.toml --duration 5 --out w40.h5 --particles-every 0.5\n"
      "  granflow run config/silo_w40.toml --duration 4 --checkpoint-every 1 --checkpoint-dir ckpt\n"
      "  granflow run --restore ckpt/checkpoint_step000001234_t2.0012.h5 --duration 6 --out rest.h5");
  return cmd;
}

int run_command(const RunOptions& o) {
  setup_logging(o.quiet && !o.log_level_given ? "warn" : o.log_level);
  auto cli = logger("cli");
  const Stopwatch wall;

  if (o.scene.empty() == o.restore.empty()) throw UsageError("run: give a scene file or --restore CKPT.h5");
  std::unique_ptr<RunModel> model;
  Scene scene;
  if (o.restore.empty()) {
    scene = load_scene(o.scene, o.sets);
    cli->info("scene '{}' from {}{}", scene.name, o.scene,
              o.sets.empty() ? "" : fmt::format(" with --set {}", fmt::join(o.sets, ", ")));
  } else {
    RestoredRun restored = restore_run(o.restore, o.sets);
    scene = std::move(restored.scene);
    model = std::move(restored.model);
    cli->info("scene '{}' from the checkpoint {}", scene.name, o.restore);
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // A file-size limit makes a write fail with EFBIG (an OutputError the run
  // reports) instead of killing the process (as granflowd does).
  std::signal(SIGXFSZ, SIG_IGN);

  RunSummary summary;
  summary.scene = scene.name;
  if (!o.out.empty()) summary.out = o.out;
  std::unique_ptr<SessionWriterThread> writer;
  std::exception_ptr failure;
  try {
    run_model(o, scene, summary, model, writer);
    if (writer) writer->close();
  } catch (const std::exception& e) {
    summary.status = e.what();
    failure = std::current_exception();
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  summary.wall_seconds = wall.seconds();
  if (writer) {
    // The frames queued when the run stopped go to disk too; closed here (the
    // frames written so far stay), a failure among them is logged.
    try {
      writer->close();
    } catch (const std::exception& e) {  // only after a failed run: a finished one closed it above
      if (summary.status != e.what()) logger("io")->error("{}: the last frames were not written: {}", o.out, e.what());
    }
    summary.frames = writer->frames(), summary.snapshots = writer->snapshots();
    if (writer->failed()) {
      logger("io")->error("{}: the session stopped at a failed write and was never closed; its {} frames and {} "
                          "particle snapshots written before are on disk: repair it with "
                          "`h5clear -s --increment {}` (hdf5-tools; docs/session.md) before opening it, then "
                          "`granflow xdmf {}` makes its ParaView sidecar",
                          o.out, summary.frames, summary.snapshots, o.out, o.out);
    } else if (summary.frames > 0) {
      // The ParaView sidecar of what was recorded, also after an interrupt or a
      // failure of the model (a failed write leaves none: the session needs its
      // repair first, and the disk that refused it would likely refuse the sidecar).
      try {
        const Stopwatch xdmf_clock;
        const XdmfSidecar s = writer->finish_sidecar();
        logger("io")->info("XDMF sidecar {} ({} frames, {} particle snapshots, {:.3g} MB, {:.3g} s)", s.xdmf_path,
                           s.frames, s.snapshots, double(s.bytes) / 1e6, xdmf_clock.seconds());
      } catch (const std::exception& e) {
        logger("io")->error("XDMF sidecar not written: {}", e.what());
        if (!failure) {  // else the run's own failure decides the status and the exit code
          summary.status = std::string("XDMF sidecar not written: ") + e.what();
          failure = std::current_exception();
        }
      }
    }
  }
  if (model) {
    const ContinuumSolver& solver = model->continuum();
    summary.sim_time = solver.time();
    summary.continuum_steps = solver.steps();
    summary.dt = solver.dt();
    summary.discharged_mass = solver.discharged_mass();
    summary.phi_mean = model->phi_mean();
    summary.clamps = model->clamps();
    const ClampTally& clamps = *summary.clamps;
    logger("model")->info(
        "clamps: phi capped {:.3g} d^3 in the transport, {:.3g} d^3 in the feedback (most at once {:.3g}; {} cell "
        "updates), floored {:.3g} d^3, stranded {:.3g} d^3; {} particle advections stopped at a wall (largest {:.3g} d)",
        clamps.phi.capped, clamps.phi.feedback_capped, clamps.phi.feedback_capped_largest, clamps.phi.capped_cells,
        clamps.phi.floored, clamps.phi.stranded,
        clamps.particles.pushed_inside, clamps.particles.largest_push);
    if (model->coupled()) {
      summary.particles_initial = model->particles_initial();
      summary.particles_final = model->particles_in();
      summary.discharged = model->discharged();
      summary.discrete_steps = model->discrete_steps();
      summary.max_overlap = model->max_overlap();
      logger("model")->info("particles: {} at t = 0, {} now, {} discharged; {} discrete steps, max overlap {:.3g} d",
                            model->particles_initial(), model->particles_in(), model->discharged(),
                            model->discrete_steps(), model->max_overlap());
    }
    summary.phases = model->phases();
    logger("model")->info("phases: {}", phases_text(summary.phases));
  }
  if (!o.summary_json.empty()) {
    try {
      write_summary_json(o.summary_json, summary);
      logger("io")->info("summary written to {}", o.summary_json);
    } catch (const OutputError& e) {
      if (!failure) throw;
      logger("io")->error("{}", e.what());  // report it, but the run's own failure decides the exit code
    }
  }
  if (failure) std::rethrow_exception(failure);

  cli->info("done: t = {:.4g} tau, {} steps, {} frames{}, {:.3g} s wall ({:.3g} tau/s)", summary.sim_time,
            summary.continuum_steps, summary.frames,
            summary.discharged ? fmt::format(", {} particles discharged", *summary.discharged) : "",
            summary.wall_seconds,
            summary.wall_seconds > 0 ? summary.sim_time / summary.wall_seconds : 0.0);
  return 0;
}

}  // namespace granflow
