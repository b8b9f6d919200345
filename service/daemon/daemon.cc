#include "daemon/daemon.hh"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>
#include <thread>

#include <unistd.h>

#include <fmt/format.h>

#include "run/logging.hh"
#include "dds/field_frame_builder.hh"
#include "io/scene_file.hh"
#include "model/errors.hh"

namespace fdds = eprosima::fastdds::dds;

namespace granflow {

namespace {

/// Largest node speed (sqrt(g d)) at which the silo counts as at rest.
constexpr double kRestSpeed = 1e-3;
/// Sim time (tau) the silo must stay at rest before the daemon stops stepping.
constexpr double kRestTime = 2.0;
/// Commands handled per pass of the step loop (the rest wait for the next pass).
constexpr std::size_t kMaxCommandsPerBatch = 64;
/// A backlog larger than this (wall seconds) is dropped, not caught up.
constexpr double kMaxBacklogSeconds = 1.0;
/// Longest wait between looks at the stop flag and the clocks.
constexpr auto kMaxWait = std::chrono::milliseconds(50);
/// Particles per ParticleFrame at most (every stride-th particle is sent).
constexpr size_t kMaxParticlesPerFrame = 20000;

/// Whether the scene has a pushed base section.
bool has_plate(const Scene& scene) { return scene.push.x_max > scene.push.x_min; }

const char* mode_name(bool paused, bool idle, bool failed) {
  return failed ? "failed" : paused ? "paused" : idle ? "idle" : "running";
}

}  // namespace

Daemon::Daemon(const DaemonOptions& options, const Scene& scene, const dds::TransportConfig& transport,
               std::unique_ptr<RunModel> restored)
    : options_(options),
      scene_(scene),
      seconds_per_tau_(seconds_per_tau(options.bead_diameter)),
      pacer_(pace_factor(options.pace), seconds_per_tau_) {
  dds::validate_unit_name(options_.unit);
  dds::validate_domain_id(options_.domain);
  build_model(std::move(restored));
  start_recording();
  if (!options_.metrics.empty()) {
    metrics_ = std::make_unique<DaemonMetrics>(options_.metrics, options_.unit);
    logger("daemon")->info("Prometheus metrics on http://{}/metrics (port {})", options_.metrics, metrics_->port());
  }

  auto log = logger("dds");
  participant_ = std::make_unique<dds::Participant>(options_.domain, "granflowd/" + options_.unit, transport);
  ack_writer_ = participant_->create_writer(options_.unit, dds::TopicKind::ack, &inbox_.ack_readers());
  state_writer_ = participant_->create_writer(options_.unit, dds::TopicKind::state);
  status_writer_ = participant_->create_writer(options_.unit, dds::TopicKind::status);
  fields_ = std::make_unique<SampleHandoff<granflow::FieldFrame>>(
      participant_->create_writer(options_.unit, dds::TopicKind::fields, &fields_readers_));
  particles_ = std::make_unique<SampleHandoff<granflow::ParticleFrame>>(
      participant_->create_writer(options_.unit, dds::TopicKind::particles, &particles_readers_));
  command_reader_ = participant_->create_reader(options_.unit, dds::TopicKind::command, &inbox_);
  log->info("unit '{}' on domain {}: topics rt/granflow/{}/...", options_.unit, options_.domain, options_.unit);
}

Daemon::~Daemon() {
  // Fixed order: publisher threads joined, listener removed, entities deleted.
  if (fields_) fields_->stop();
  if (particles_) particles_->stop();
  if (command_reader_) {
    command_reader_->set_listener(nullptr);
    participant_->delete_reader(command_reader_);
  }
  participant_.reset();  // deletes the writers, topics, publisher, subscriber, participant
  logger("dds")->info("DDS entities deleted");
}

void Daemon::build_model(std::unique_ptr<RunModel> restored) {
  auto log = logger("model");
  const auto start = Clock::now();
  const bool fresh = !restored;  // else restored from a checkpoint, already past its equilibrium
  model_ = fresh ? make_run_model(scene_) : std::move(restored);
  model_->set_threads(options_.threads);  // the initial equilibrium runs on the threads too
  if (fresh) {
    const Grid& g = model_->continuum().grid();
    log->info("grid {} x {} x {} cells, h = {:g} d, hy = {:g} d; dt = {:.4g} tau", g.nx, g.ny, g.nz, g.h, g.hy,
              model_->continuum().dt());
    const EquilibriumReport relax = model_->relax_to_equilibrium();
    log->info("initial equilibrium: {} relaxation steps, residual {:.3g}, model ready in {:.3g} s", relax.steps,
              relax.residual, std::chrono::duration<double>(Clock::now() - start).count());
  }
  // Checkpoints count from the model's start (0 after a reset, or the checkpoint's time).
  if (options_.checkpoint_every > 0)
    checkpoints_ = std::make_unique<Checkpointer>(options_.checkpoint_every, options_.checkpoint_dir,
                                                  scene_to_toml(scene_), model_->time());
  failure_.clear();
  rest_since_ = -1;
  idle_ = false;
  last_frame_step_ = -1;
  status_sim_ = model_->time();
  status_discharged_ = model_->discharged();
  status_wall_ = Clock::now();
  interval_running_ = false;
  pacer_.restart(model_->time(), Clock::now());
}

void Daemon::start_recording() {
  if (options_.record.empty()) return;
  RecorderOptions r{.path = options_.record,
                    .hz = options_.record_hz.value_or(options_.fields_hz),
                    .particles_every = options_.record_particles_every,
                    .max_mb = options_.record_max_mb,
                    .max_seconds = options_.record_max_seconds};
  std::optional<ParticleRecording> particles;
  if (model_->coupled()) {
    particles.emplace();
    particles->max_particles = std::max(1L, model_->particles_initial());
    particles->box[0] = scene_.container.width;
    particles->box[1] = scene_.container.depth;
    particles->box[2] = scene_.container.height;
    if (const char* user = std::getenv("USER"); user && *user) particles->author = user;
    particles->creator_version = GRANFLOW_VERSION;
  }
  RecordingInfo info;
  info.writer = "granflowd";
  info.unit = options_.unit;
  info.bead_diameter = options_.bead_diameter;
  recorder_ = std::make_unique<SessionRecorder>(r, model_->continuum().grid(), scene_to_toml(scene_), particles, info);
  logger("io")->info("recording to {}: {:g} frames per s{}{}", options_.record, r.hz,
                     r.particles_every > 0 ? fmt::format(", particles every {:g} tau", r.particles_every) : "",
                     r.max_mb > 0 || r.max_seconds > 0
                         ? fmt::format(", next file past {:g} MB or {:g} s (0 = no limit)", r.max_mb, r.max_seconds)
                         : "");
}

Daemon::Mode Daemon::mode() const {
  if (!failure_.empty()) return Mode::failed;
  if (paused_) return Mode::paused;
  if (idle_) return Mode::idle;
  return Mode::running;
}

void Daemon::step() {
  try {
    model_->step();
  } catch (const std::exception& e) {
    failure_ = e.what();
    logger("model")->error("numerical failure, stepping stopped until reset: {}", failure_);
    publish_status(Clock::now());
    return;
  }
  check_rest();
  checkpoint(false);
}

void Daemon::checkpoint(bool final) {
  if (!checkpoints_ || !failure_.empty()) return;
  try {
    if (final) checkpoints_->write(*model_);
    else checkpoints_->after_step(*model_);
  } catch (const std::exception& e) {
    logger("io")->error("checkpoint not written (the model keeps running): {}", e.what());
  }
}

void Daemon::check_rest() {
  const ContinuumSolver& s = model_->continuum();
  bool still = !s.orifice_open();
  if (still && s.push_speed() != 0) {
    const bool at_top = s.push_speed() > 0 && s.plate_height() >= scene_.push.z_max;
    const bool at_base = s.push_speed() < 0 && s.plate_height() <= 0;
    still = !has_plate(scene_) || at_top || at_base;
  }
  if (still) {
    const std::vector<double>& v = s.node_velocity();
    double max_sq = 0;
    for (size_t i = 0; i + 2 < v.size(); i += 3) max_sq = std::max(max_sq, v[i] * v[i] + v[i + 1] * v[i + 1] + v[i + 2] * v[i + 2]);
    still = max_sq < kRestSpeed * kRestSpeed;
  }
  if (!still) {
    rest_since_ = -1;
    return;
  }
  if (rest_since_ < 0) rest_since_ = s.time();
  if (s.time() - rest_since_ >= kRestTime) {
    idle_ = true;
    logger("daemon")->info("at rest with the orifice closed since t = {:.4g} tau: idle until a command arrives",
                           rest_since_);
    publish_status(Clock::now());
  }
}

// ---------------------------------------------------------------- commands

dds::CommandContext Daemon::command_context() const {
  const ContinuumSolver& s = model_->continuum();
  return {.unit = options_.unit,
          .has_plate = has_plate(scene_),
          .plate_height = s.plate_height(),
          .plate_z_max = scene_.push.z_max,
          .container_width = scene_.container.width,
          .orifice_center = scene_.orifice.center,
          .failed = !failure_.empty()};
}

void Daemon::handle_commands() {
  // A bounded batch per pass of the loop, so a client flooding commands costs
  // its own answers latency but never stops the steps and Status of the rest.
  std::deque<granflow::BoundaryCommand> commands = inbox_.take(kMaxCommandsPerBatch);
  if (commands.empty()) return;
  // In seq order per source: each source's commands are sorted by seq within
  // the slots that source occupies in the batch (one writer's samples arrive
  // in order already; this keeps it so whatever the transport does).
  std::map<std::string, std::vector<size_t>> slots;
  for (size_t i = 0; i < commands.size(); ++i) slots[commands[i].source()].push_back(i);
  for (const auto& [source, where] : slots) {
    std::vector<granflow::BoundaryCommand> own;
    for (size_t i : where) own.push_back(commands[i]);
    std::stable_sort(own.begin(), own.end(), [](const auto& a, const auto& b) { return a.seq() < b.seq(); });
    for (size_t k = 0; k < where.size(); ++k) commands[where[k]] = own[k];
  }
  bool reset = false;
  for (const auto& command : commands) {
    apply(command);
    reset |= command.kind() == granflow::RESET && last_accepted_source_ == command.source() &&
             last_accepted_seq_ == command.seq();
  }
  publish_state();
  if (reset) publish_status(Clock::now());  // the restarted model's health at once
}

void Daemon::apply(const granflow::BoundaryCommand& c) {
  auto log = logger("daemon");
  const dds::Verdict verdict = dds::judge_command(c, command_context(), seqs_);
  const std::string& reason = verdict.reason;
  if (c.unit() == options_.unit && c.seq() >= 1 && dds::source_rejection(c.source()).empty())
    seqs_.record(c.source(), c.seq());
  if (!reason.empty()) {
    log->warn("rejected {} seq {} from '{}': {}", dds::kind_name(c.kind()), c.seq(), dds::printable(c.source(), 64),
              reason);
    last_rejected_source_ = dds::printable(c.source());
    last_rejected_seq_ = c.seq();
    last_rejected_reason_ = reason;
    acknowledge(c, false, reason);
    if (metrics_) metrics_->command(false, verdict.rule);
    return;
  }
  const bool was_stopped = mode() != Mode::running;
  switch (c.kind()) {
    case granflow::ORIFICE_OPEN:
      if (c.orifice_width() > 0) model_->set_orifice_width(c.orifice_width());
      model_->set_orifice_open(true);
      break;
    case granflow::ORIFICE_CLOSE: model_->set_orifice_open(false); break;
    case granflow::SET_PUSH_SPEED: model_->set_push_speed(c.push_speed()); break;
    case granflow::PAUSE: paused_ = true; break;
    case granflow::RESUME: paused_ = false; break;
    case granflow::RESET:
      log->info("reset: restarting the scene from its initial packing");
      paused_ = false;
      try {
        build_model();
      } catch (const std::exception& e) {
        failure_ = fmt::format("reset failed: {}", e.what());
        log->error("{}", failure_);
        acknowledge(c, false, failure_);
        if (metrics_) metrics_->command(false, "reset_failed");
        return;
      }
      break;
  }
  // Any accepted command wakes an idle model; the pace restarts from now.
  idle_ = false;
  rest_since_ = -1;
  if (was_stopped && mode() == Mode::running) pacer_.restart(model_->time(), Clock::now());
  log->info("applied {} seq {} from '{}' at t = {:.6g} tau{}", dds::kind_name(c.kind()), c.seq(), c.source(),
            model_->time(),
            c.kind() == granflow::SET_PUSH_SPEED ? fmt::format(" (push speed {:g})", c.push_speed()) : "");
  last_accepted_source_ = c.source();
  last_accepted_seq_ = c.seq();
  acknowledge(c, true, "");
  if (metrics_) metrics_->command(true, "");
}

void Daemon::acknowledge(const granflow::BoundaryCommand& c, bool accepted, const std::string& reason) {
  granflow::CommandAck ack;
  ack.unit(options_.unit);
  ack.source(c.source());
  ack.seq(c.seq());
  ack.accepted(accepted);
  ack.reason(reason);
  ack.sim_time_applied(model_->time());
  if (!ack_writer_->write(&ack)) logger("dds")->error("ack of seq {} from '{}' not written", c.seq(), c.source());
  if (recorder_) recorder_->record_command(c, accepted, reason, model_->time());
}

// ---------------------------------------------------------------- publishing

void Daemon::publish_state() {
  const ContinuumSolver& s = model_->continuum();
  granflow::BoundaryState state;
  state.unit(options_.unit);
  state.sim_time(s.time());
  state.orifice_open(s.orifice_open());
  state.orifice_width(s.state().orifice_width);
  state.push_speed(s.push_speed());
  state.plate_height(has_plate(scene_) ? s.plate_height() : 0.0);
  state.has_plate(has_plate(scene_));
  state.paused(paused_);
  state.last_accepted_source(last_accepted_source_);
  state.last_accepted_seq(last_accepted_seq_);
  state.last_rejected_source(last_rejected_source_);
  state.last_rejected_seq(last_rejected_seq_);
  state.last_rejected_reason(last_rejected_reason_);
  if (!state_writer_->write(&state)) logger("dds")->error("BoundaryState not written");
  if (recorder_) recorder_->record_state(state);
}

std::string Daemon::health(std::string& message) const {
  switch (mode()) {
    case Mode::failed: message = failure_; return "failed";
    case Mode::paused: message = "paused by command"; return "paused";
    case Mode::idle:
      message = fmt::format("at rest with the orifice closed since t = {:.4g} tau; wakes on a command", rest_since_);
      return "idle";
    case Mode::running: break;
  }
  if (lagged_) {
    message = fmt::format("cannot keep pace {}: dropped a backlog over {:g} s", options_.pace, kMaxBacklogSeconds);
    return "lagging";
  }
  message = "";
  return "ok";
}

void Daemon::publish_status(Clock::time_point now) {
  const double wall = std::chrono::duration<double>(now - status_wall_).count();
  const double sim = model_->time() - status_sim_;
  const long discharged = model_->discharged();
  granflow::Status status;
  status.unit(options_.unit);
  status.sim_time(model_->time());
  status.wall_time(std::chrono::duration<double>(now - started_).count());
  status.tau_per_wall_second(wall > 0 ? sim / wall : 0);
  status.real_time_factor(wall > 0 ? sim * seconds_per_tau_ / wall : 0);
  status.requested_pace(pacer_.unpaced() ? 0 : pace_factor(options_.pace));
  status.continuum_steps(static_cast<uint64_t>(model_->continuum().steps()));
  status.discrete_steps(static_cast<uint64_t>(model_->discrete_steps()));
  status.particles(static_cast<uint64_t>(model_->particles_in()));
  status.discharged(static_cast<uint64_t>(discharged));
  status.discharge_rate(sim > 0 ? (discharged - status_discharged_) / sim : 0);
  const ClampTally clamps = model_->clamps();
  status.solid_clamped(clamps.phi.capped + clamps.phi.feedback_capped + clamps.phi.floored + clamps.phi.stranded);
  status.particles_pushed_inside(static_cast<uint64_t>(clamps.particles.pushed_inside));
  // Lagging: a dropped backlog, or a measured pace well below the requested
  // one over an interval spent running.
  if (interval_running_ && mode() == Mode::running && !pacer_.unpaced() && wall > 0.2 &&
      status.real_time_factor() < 0.8 * status.requested_pace())
    lagged_ = true;
  std::string message;
  status.health(health(message));
  status.health_message(message);
  for (const auto& [name, seconds] : model_->phases()) {
    granflow::PhaseSeconds p;
    p.name(name);
    p.seconds(seconds);
    status.phases().push_back(p);
  }
  status.field_frames(static_cast<uint64_t>(fields_->written()));
  status.field_frames_skipped(static_cast<uint64_t>(fields_->dropped()));
  status.recording(recorder_ ? recorder_->description() : "off");
  if (recorder_) {
    granflow::PhaseSeconds p;
    p.name("record");
    p.seconds(recorder_->loop_seconds());
    status.phases().push_back(p);
    status.recorded_frames(recorder_->frames_written());
    status.recorded_frames_dropped(recorder_->frames_dropped());
  }
  if (!status_writer_->write(&status)) logger("dds")->error("Status not written");
  if (recorder_) recorder_->record_status(status);
  if (metrics_) {
    std::error_code ec;
    const auto bytes = recorder_ ? std::filesystem::file_size(recorder_->current_path(), ec) : 0;
    metrics_->observe(status, ec ? 0.0 : static_cast<double>(bytes));
  }
  logger("daemon")->debug("status: t = {:.4g} tau, {:.3g} x real time, health {}", status.sim_time(),
                          status.real_time_factor(), status.health());
  status_wall_ = now;
  status_sim_ = model_->time();
  status_discharged_ = discharged;
  lagged_ = false;
  interval_running_ = mode() == Mode::running;
}

void Daemon::offer_frames() {
  if (!failure_.empty()) return;  // a failed model's fields are not a state anyone should read
  const long step = model_->continuum().steps();
  if (step == last_frame_step_) return;  // paused or idle: nothing new
  bool offered = false;
  if (fields_readers_.readers() > 0) {
    offered |= fields_->offer([this](granflow::FieldFrame& frame) {
      dds::fill_field_frame(frame, options_.unit, model_->continuum().grid(), model_->frame(velocity_scratch_));
    });
  }
  if (particles_readers_.readers() > 0 && model_->particles()) {
    offered |= particles_->offer([this](granflow::ParticleFrame& frame) {
      const Particles& p = *model_->particles();
      const size_t stride = std::max<size_t>(1, (p.size() + kMaxParticlesPerFrame - 1) / kMaxParticlesPerFrame);
      frame.unit(options_.unit);
      frame.step(static_cast<uint64_t>(model_->continuum().steps()));
      frame.sim_time(model_->time());
      frame.total(static_cast<uint32_t>(p.size()));
      frame.stride(static_cast<uint32_t>(stride));
      frame.position().clear();
      frame.diameter().clear();
      frame.id().clear();
      for (size_t i = 0; i < p.size(); i += stride) {
        frame.position().insert(frame.position().end(),
                                {static_cast<float>(p.x[i]), static_cast<float>(p.y[i]), static_cast<float>(p.z[i])});
        frame.diameter().push_back(static_cast<float>(p.diameter[i]));
        frame.id().push_back(p.id[i]);
      }
    });
  }
  if (offered) last_frame_step_ = step;
}

// ---------------------------------------------------------------- the loop

void Daemon::stall_for_test(const std::atomic<bool>& stop) const {
  static const char* const stall_file = std::getenv("GRANFLOWD_TEST_STALL_FILE");
  if (!stall_file || access(stall_file, F_OK) != 0) return;
  logger("daemon")->warn("test hook: the loop stalls while {} exists", stall_file);
  while (!stop.load() && access(stall_file, F_OK) == 0) std::this_thread::sleep_for(kMaxWait);
  logger("daemon")->warn("test hook: the loop goes on");
}

void Daemon::run(const std::atomic<bool>& stop) {
  auto log = logger("daemon");
  log->info("serving unit '{}' (pid {}): pace {}{}, fields {:g} Hz, status {:g} Hz{}", options_.unit, getpid(),
            options_.pace,
            pacer_.unpaced() ? "" : fmt::format(" ({:.4g} tau per s)", pacer_.tau_per_wall_second()),
            options_.fields_hz, options_.status_hz,
            options_.duration ? fmt::format(", until t = {:g} tau", *options_.duration) : "");
  const auto period = [](double hz) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / hz));
  };
  const Clock::duration fields_period = period(options_.fields_hz), status_period = period(options_.status_hz);
  Clock::time_point next_fields = Clock::now(), next_status = Clock::now();
  pacer_.restart(model_->time(), Clock::now());
  status_wall_ = Clock::now();
  interval_running_ = false;  // the first Status has no interval to judge
  publish_state();
  publish_status(status_wall_);
  notifier_.ready(fmt::format("serving unit '{}' from t = {:.6g} tau", options_.unit, model_->time()));
  const char* last_mode = "";

  while (!stop.load()) {
    stall_for_test(stop);
    notifier_.watchdog(Clock::now());
    handle_commands();
    if (options_.duration && model_->time() >= *options_.duration - 1e-12) {
      log->info("reached --duration {:g} tau", *options_.duration);
      break;
    }
    Clock::time_point now = Clock::now();
    if (now >= next_fields) {
      offer_frames();
      next_fields = std::max(next_fields + fields_period, now);
    }
    if (recorder_) recorder_->tick(*model_, failure_.empty(), now);
    if (now >= next_status) {
      publish_state();
      publish_status(now);
      next_status = std::max(next_status + status_period, now);
    }
    const char* m = mode_name(paused_, idle_, !failure_.empty());
    if (m != last_mode) {
      log->debug("mode {}", m);
      last_mode = m;
    }
    if (mode() != Mode::running) interval_running_ = false;
    Clock::time_point wake = std::min({next_fields, next_status, now + kMaxWait});
    if (recorder_) wake = std::min(wake, recorder_->next_frame_due());
    if (mode() == Mode::running) {
      if (pacer_.unpaced() || pacer_.target(now) > model_->time()) {
        if (pacer_.backlog_seconds(model_->time(), now) > kMaxBacklogSeconds) {
          // Warned once (then at debug level): Status says "lagging" for as long as it lasts.
          log->log(backlogs_dropped_++ == 0 ? spdlog::level::warn : spdlog::level::debug,
                   "cannot keep pace {} at t = {:.4g} tau: dropping a backlog of {:.3g} s (Status health: lagging)",
                   options_.pace, model_->time(), pacer_.backlog_seconds(model_->time(), now));
          pacer_.restart(model_->time(), now);
          lagged_ = true;
        }
        step();
        continue;
      }
      wake = std::min(wake, pacer_.when(model_->time()));
    }
    inbox_.wait_until(wake);
  }
  notifier_.stopping(fmt::format("stopping at t = {:.6g} tau", model_->time()));
  log->info("stopping at t = {:.6g} tau after {} continuum steps", model_->time(), model_->continuum().steps());
  checkpoint(true);
  publish_state();
  publish_status(Clock::now());
}

}  // namespace granflow
