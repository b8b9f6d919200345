#include "cli/run_command.hh"

#include <chrono>
#include <cmath>
#include <csignal>
#include <exception>
#include <memory>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "cli/logging.hh"
#include "cli/progress.hh"
#include "cli/summary_json.hh"
#include "io/scene_file.hh"
#include "io/session_writer.hh"
#include "model/continuum_solver.hh"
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

void record_frame(SessionWriter& writer, const ContinuumSolver& solver) {
  const std::vector<double> velocity = solver.cell_velocity();
  writer.append({.time = solver.time(),
                 .step = solver.steps(),
                 .phi = solver.phi(),
                 .velocity = velocity,
                 .stress = solver.stress(),
                 .surface = solver.level_set()});
  logger("io")->debug("frame {} at t = {:.6g} tau (step {})", writer.frames() - 1, solver.time(), solver.steps());
}

std::string phases_text(const PhaseTimings& t) {
  std::string out;
  for (size_t i = 0; i < t.names().size(); ++i)
    out += fmt::format("{}{} {:.3g} s", i ? ", " : "", t.names()[i], t.seconds()[i]);
  return out.empty() ? "none" : out;
}

/// The stepping part of a run, from the solver's construction on; fills `summary`.
void run_solver(const RunOptions& o, const Scene& scene, RunSummary& summary,
                std::unique_ptr<ContinuumSolver>& solver, std::unique_ptr<SessionWriter>& writer) {
  auto model = logger("model");
  solver = std::make_unique<ContinuumSolver>(scene);
  const Grid& g = solver->grid();
  model->info("grid {} x {} x {} cells, h = {:g} d, hy = {:g} d; c_p = {:.4g} d/tau, dt = {:.4g} tau", g.nx, g.ny,
              g.nz, g.h, g.hy, solver->wave_speed(), solver->dt());

  const Stopwatch relax_clock;
  const EquilibriumReport relax = solver->relax_to_equilibrium();
  summary.relax_steps = relax.steps;
  summary.relax_residual = relax.residual;
  summary.relax_converged = relax.converged;
  model->info("initial equilibrium: {} relaxation steps, bulk residual {:.3g} ({}), {:.3g} s", relax.steps,
              relax.residual, relax.converged ? "converged" : "NOT converged", relax_clock.seconds());

  if (!o.out.empty()) {
    writer = std::make_unique<SessionWriter>(o.out, g, scene_to_toml(scene));
    logger("io")->info("recording to {} every {:g} tau", o.out, o.frame_every);
    record_frame(*writer, *solver);
  }

  const long frames = std::max(0L, static_cast<long>(std::ceil(o.duration / o.frame_every - 1e-9)));
  const Stopwatch clock;
  Progress progress(Progress::mode_for_stderr(o.quiet), o.duration);
  for (long k = 1; k <= frames; ++k) {
    solver->advance_to(std::min(k * o.frame_every, o.duration));
    if (writer) record_frame(*writer, *solver);
    progress.update(solver->time(), clock.seconds());
    if (g_signal) throw Interrupted(g_signal);
  }
  progress.finish(solver->time(), clock.seconds());
}

}  // namespace

Interrupted::Interrupted(int sig)
    : std::runtime_error(fmt::format("interrupted by signal {} ({})", sig, sig == SIGINT ? "SIGINT" : "SIGTERM")),
      signal(sig) {}

CLI::App* add_run_command(CLI::App& app, RunOptions& o) {
  CLI::App* cmd = app.add_subcommand("run", "Run one scene headless and record it to an HDF5 session file.");
  cmd->add_option("scene", o.scene, "Scene file (TOML, see docs/scene.md)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--duration", o.duration, "Sim time to run to, tau")->capture_default_str()->check(
      CLI::NonNegativeNumber);
  cmd->add_option("--set", o.sets, "Override a scene key, e.g. --set grid.h=1.25 (repeatable)")
      ->type_name("SECTION.KEY=VALUE")
      ->allow_extra_args(false);
  cmd->add_option("--out", o.out, "Session file to record (HDF5, see docs/session.md); none if not given")
      ->type_name("FILE.h5");
  cmd->add_option("--frame-every", o.frame_every, "Sim time between recorded frames, tau")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--summary-json", o.summary_json, "Write a JSON summary of the run here")->type_name("FILE");
  cmd->add_flag("-q,--quiet", o.quiet, "No progress output (and log level warn unless --log-level is given)");
  cmd->add_option("--log-level", o.log_level, "Log level of all subsystems (cli, io, model)")
      ->capture_default_str()
      ->check(CLI::IsMember(log_level_names()))
      ->each([&o](const std::string&) { o.log_level_given = true; });
  cmd->footer(
      "Example:\n  granflow run config/silo_seed.toml --duration 20 --set orifice.width=6.5 --out silo.h5 "
      "--summary-json silo.json");
  return cmd;
}

int run_command(const RunOptions& o) {
  setup_logging(o.quiet && !o.log_level_given ? "warn" : o.log_level);
  auto cli = logger("cli");
  const Stopwatch wall;

  const Scene scene = load_scene(o.scene, o.sets);
  cli->info("scene '{}' from {}{}", scene.name, o.scene,
            o.sets.empty() ? "" : fmt::format(" with --set {}", fmt::join(o.sets, ", ")));

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  RunSummary summary;
  summary.scene = scene.name;
  if (!o.out.empty()) summary.out = o.out;
  std::unique_ptr<ContinuumSolver> solver;
  std::unique_ptr<SessionWriter> writer;
  std::exception_ptr failure;
  try {
    run_solver(o, scene, summary, solver, writer);
    if (writer) writer->close();
  } catch (const std::exception& e) {
    summary.status = e.what();
    failure = std::current_exception();
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  summary.wall_seconds = wall.seconds();
  if (writer) summary.frames = writer->frames();
  writer.reset();  // close the session (the frames written so far stay) before reporting
  if (solver) {
    summary.sim_time = solver->time();
    summary.continuum_steps = solver->steps();
    summary.dt = solver->dt();
    summary.discharged_mass = solver->discharged_mass();
    const PhaseTimings& t = solver->timings();
    for (size_t i = 0; i < t.names().size(); ++i) summary.phases.emplace_back(t.names()[i], t.seconds()[i]);
    logger("model")->info("phases: {}", phases_text(t));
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

  cli->info("done: t = {:.4g} tau, {} steps, {} frames, {:.3g} s wall ({:.3g} tau/s)", summary.sim_time,
            summary.continuum_steps, summary.frames, summary.wall_seconds,
            summary.wall_seconds > 0 ? summary.sim_time / summary.wall_seconds : 0.0);
  return 0;
}

}  // namespace granflow
