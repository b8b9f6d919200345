#include "daemon/session_recorder.hh"

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>

#include <stdexcept>

#include <fmt/format.h>

#include "run/logging.hh"

namespace granflow {

std::string recording_part_path(const std::string& path, int part) {
  if (part == 0) return path;
  const std::filesystem::path p(path);
  std::filesystem::path out = p;
  out.replace_filename(fmt::format("{}-{:03d}{}", p.stem().string(), part, p.extension().string()));
  return out.string();
}

namespace {

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

/// Size of the file at `path` in bytes (0 if it cannot be read).
double file_bytes(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? static_cast<double>(st.st_size) : 0.0;
}

}  // namespace

SessionRecorder::SessionRecorder(const RecorderOptions& options, const Grid& grid, std::string scene_toml,
                                 std::optional<ParticleRecording> particles, RecordingInfo info)
    : options_(options),
      grid_(grid),
      scene_toml_(std::move(scene_toml)),
      particles_(std::move(particles)),
      info_(std::move(info)),
      frame_period_(std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / options.hz))),
      current_path_(options.path),
      thread_([this] { loop(); }) {}

SessionRecorder::~SessionRecorder() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
}

double SessionRecorder::wall_now() const { return std::chrono::duration<double>(Clock::now() - started_).count(); }

// ---------------------------------------------------------------- the loop's side

bool SessionRecorder::has_room() const {
  std::lock_guard lock(mutex_);
  return pending_frames_ < kMaxPendingFrames;
}

bool SessionRecorder::push(Item item, bool frame) {
  {
    std::lock_guard lock(mutex_);
    if (!failure_.empty()) return false;  // nothing more is recorded after a failure
    if (frame ? pending_frames_ >= kMaxPendingFrames : queue_.size() >= kMaxPendingRows) {
      ++(frame ? frames_dropped_ : rows_dropped_);
      return false;
    }
    if (frame) ++pending_frames_;
    queue_.push_back(std::move(item));
  }
  wake_.notify_one();
  return true;
}

void SessionRecorder::tick(const RunModel& model, bool model_ok, Clock::time_point now) {
  if (!model_ok) return;  // a failed model's fields are not a state anyone should read
  const long step = model.continuum().steps();
  const double time = model.time();
  const bool frame_due = now >= next_frame_ && step != last_step_;
  const bool reset = last_time_ >= 0 && (time < last_time_ || step < last_step_);
  const bool snapshot_due = options_.particles_every > 0 && model.particles() &&
                            (reset || time >= next_snapshot_ - 1e-9 * options_.particles_every);
  if (!frame_due && !snapshot_due && !reset) return;
  const auto start = Clock::now();
  if (reset) {
    push(NewPart{}, false);
    next_snapshot_ = 0;
    next_frame_ = now;
  }
  if (frame_due || reset) {
    FrameItem f{wall_now(), OwnedFrame::copy_of(model.frame(velocity_scratch_))};
    if (push(std::move(f), true))
      logger("io")->debug("handed frame {} (t = {:.6g} tau) to the recording", ++frames_handed_, time);
    next_frame_ = std::max(next_frame_ + frame_period_, now);
    last_step_ = step;
    last_time_ = time;
  }
  // A snapshot that finds the handoff full waits for the next pass (late, not lost).
  if (options_.particles_every > 0 && model.particles() && time >= next_snapshot_ - 1e-9 * options_.particles_every &&
      has_room()) {
    const Particles& p = *model.particles();
    SnapshotItem s;
    s.time = time;
    s.step = step;
    s.particles.x = p.x;
    s.particles.y = p.y;
    s.particles.z = p.z;
    s.particles.diameter = p.diameter;
    s.particles.id = p.id;
    if (push(std::move(s), true)) next_snapshot_ = (std::floor(time / options_.particles_every + 1e-9) + 1) * options_.particles_every;
  }
  loop_seconds_.store(loop_seconds_.load() + std::chrono::duration<double>(Clock::now() - start).count());
}

void SessionRecorder::record_command(const granflow::BoundaryCommand& c, bool accepted, const std::string& reason,
                                     double sim_time) {
  CommandRecord r;
  r.wall_time = wall_now();
  r.sim_time = sim_time;
  r.source.set(c.source());
  r.seq = c.seq();
  r.kind = static_cast<int32_t>(c.kind());
  r.push_speed = c.push_speed();
  r.orifice_width = c.orifice_width();
  r.accepted = accepted ? 1 : 0;
  r.reason.set(reason);
  push(r, false);
}

void SessionRecorder::record_status(const granflow::Status& s) {
  StatusRecord r;
  r.wall_time = wall_now();
  r.sim_time = s.sim_time();
  r.real_time_factor = s.real_time_factor();
  r.tau_per_wall_second = s.tau_per_wall_second();
  r.requested_pace = s.requested_pace();
  r.continuum_steps = s.continuum_steps();
  r.discrete_steps = s.discrete_steps();
  r.particles = s.particles();
  r.discharged = s.discharged();
  r.discharge_rate = s.discharge_rate();
  r.field_frames = s.field_frames();
  r.field_frames_skipped = s.field_frames_skipped();
  r.health.set(s.health());
  r.health_message.set(s.health_message());
  push(r, false);
}

void SessionRecorder::record_state(const granflow::BoundaryState& s) {
  StateRecord r;
  r.wall_time = wall_now();
  r.sim_time = s.sim_time();
  r.orifice_open = s.orifice_open() ? 1 : 0;
  r.orifice_width = s.orifice_width();
  r.push_speed = s.push_speed();
  r.plate_height = s.plate_height();
  r.has_plate = s.has_plate() ? 1 : 0;
  r.paused = s.paused() ? 1 : 0;
  r.last_accepted_source.set(s.last_accepted_source());
  r.last_accepted_seq = s.last_accepted_seq();
  r.last_rejected_source.set(s.last_rejected_source());
  r.last_rejected_seq = s.last_rejected_seq();
  r.last_rejected_reason.set(s.last_rejected_reason());
  push(r, false);
}

std::string SessionRecorder::current_path() const {
  std::lock_guard lock(mutex_);
  return current_path_;
}

std::string SessionRecorder::description() const {
  std::lock_guard lock(mutex_);
  return failure_.empty() ? "recording " + current_path_ : "failed: " + failure_;
}

// ---------------------------------------------------------------- the writer thread

bool SessionRecorder::failed() const {
  std::lock_guard lock(mutex_);
  return !failure_.empty();
}

void SessionRecorder::fail(const std::string& cause) {
  std::string reason = cause;  // one line (HDF5's write errors carry newlines)
  std::replace(reason.begin(), reason.end(), '\n', ' ');
  {
    std::lock_guard lock(mutex_);
    failure_ = reason;
    queue_.clear();
  }
  logger("io")->error("recording stopped, nothing more is written to {} (the {} frames before stay readable): {}",
                      writer_ ? writer_->path() : recording_part_path(options_.path, part_),
                      writer_ ? writer_->frames() : 0, reason);
  // The file keeps what its last successful flush put there: nothing more
  // reaches it (no flush, no close that could overwrite metadata on disk).
  if (writer_) writer_->abandon();
  writer_.reset();
  sidecar_.reset();  // a failed part gets no sidecar (its temporaries go)
}

bool SessionRecorder::ensure_open() {
  if (failed()) return false;
  if (!part_pending_) return true;
  // Never over an existing file: a daemon restarted with the same --record
  // (systemd) goes on with the next free part; the directory is made if missing.
  std::error_code ec;
  while (std::filesystem::exists(recording_part_path(options_.path, part_), ec)) ++part_;
  const std::string path = recording_part_path(options_.path, part_);
  try {
    if (const auto dir = std::filesystem::path(path).parent_path(); !dir.empty()) {
      std::filesystem::create_directories(dir, ec);
      if (ec) throw std::runtime_error(fmt::format("{}: cannot create its directory: {}", path, ec.message()));
    }
    RecordingInfo info = info_;
    info.part = part_;
    info.previous = part_ == 0 ? "" : file_name(recording_part_path(options_.path, part_ - 1));
    const ParticleRecording* particles = particles_ ? &*particles_ : nullptr;
    writer_ = std::make_unique<SessionWriter>(path, grid_, scene_toml_, particles, &info);
    sidecar_ = std::make_unique<LiveSidecar>(path, session_sidecar_layout(grid_, particles));
    part_pending_ = false;
    part_started_ = Clock::now();
    {
      std::lock_guard lock(mutex_);
      current_path_ = path;
    }
    // A part is a session by itself: it starts with the boundary state and status as they were.
    if (last_state_) writer_->append(*last_state_);
    if (last_status_) writer_->append(*last_status_);
    writer_->flush();
    logger("io")->info("recording to {} (part {})", path, part_);
  } catch (const std::exception& e) {
    fail(e.what());
    return false;
  }
  return true;
}

void SessionRecorder::close_part() {
  if (!writer_) return;
  const std::string path = writer_->path();
  const long frames = writer_->frames(), snapshots = writer_->snapshots();
  try {
    writer_->close();
  } catch (const std::exception& e) {
    fail(e.what());
    return;
  }
  writer_.reset();
  logger("io")->info("closed {}: {} frames, {} snapshots", path, frames, snapshots);
  finish_sidecar(path, frames);
}

void SessionRecorder::finish_sidecar(const std::string& path, long frames) {
  const std::unique_ptr<LiveSidecar> sidecar = std::move(sidecar_);
  if (!sidecar || frames == 0) return;  // a part without frames has no sidecar (nothing to show)
  try {
    const XdmfSidecar s = sidecar->finish();
    logger("io")->info("XDMF sidecar {} ({} frames, {} particle snapshots, {:.3g} MB)", s.xdmf_path, s.frames,
                       s.snapshots, double(s.bytes) / 1e6);
  } catch (const std::exception& e) {  // the part itself is closed and complete
    logger("io")->error("XDMF sidecar of {} not written (the recording goes on): {}", path, e.what());
  }
}

void SessionRecorder::next_part() {
  close_part();
  if (failed()) return;
  ++part_;
  part_pending_ = true;
}

void SessionRecorder::write_frame(const FrameItem& f) {
  if (writer_ && writer_->frames() > 0) {
    const bool too_big = options_.max_mb > 0 && file_bytes(writer_->path()) >= options_.max_mb * 1e6;
    const bool too_long = options_.max_seconds > 0 &&
                          std::chrono::duration<double>(Clock::now() - part_started_).count() >= options_.max_seconds;
    if (too_big || too_long) next_part();
  }
  if (!ensure_open()) return;
  const auto start = Clock::now();
  const FrameView frame = f.frame.view();
  writer_->append(frame, f.wall);
  sidecar_->add_frame(frame);
  write_seconds_ += std::chrono::duration<double>(Clock::now() - start).count();
  unflushed_rows_ = false;  // append() flushed the rows written before it too
  const uint64_t n = ++frames_written_;
  logger("io")->debug("recorded frame {} (t = {:.6g} tau, step {}), {} in this file, flushed", n, f.frame.time,
                      f.frame.step, writer_->frames());
}

void SessionRecorder::write(Item& item) {
  std::visit(
      [this](auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, NewPart>) {
          if (writer_) next_part();
        } else if constexpr (std::is_same_v<T, FrameItem>) {
          write_frame(x);
        } else if constexpr (std::is_same_v<T, SnapshotItem>) {
          if (!ensure_open()) return;
          writer_->append_particles(x.time, x.step, x.particles);
          sidecar_->add_snapshot(x.time, x.particles);
          unflushed_rows_ = false;
        } else {
          if constexpr (std::is_same_v<T, StatusRecord>) last_status_ = x;
          if constexpr (std::is_same_v<T, StateRecord>) last_state_ = x;
          if (!ensure_open()) return;
          writer_->append(x);
          unflushed_rows_ = true;
        }
      },
      item);
}

void SessionRecorder::loop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return !queue_.empty() || stopping_; });
    if (queue_.empty() && stopping_) break;
    std::deque<Item> batch;
    batch.swap(queue_);
    lock.unlock();
    for (Item& item : batch) {
      const bool frame = std::holds_alternative<FrameItem>(item) || std::holds_alternative<SnapshotItem>(item);
      if (!failed()) {
        try {
          write(item);
        } catch (const std::exception& e) {
          fail(e.what());
        }
      }
      if (frame) {
        std::lock_guard done(mutex_);
        if (pending_frames_ > 0) --pending_frames_;  // written (or given up): no longer in flight
      }
    }
    if (unflushed_rows_ && writer_ && !failed()) {
      try {
        writer_->flush();
      } catch (const std::exception& e) {
        fail(e.what());
      }
      unflushed_rows_ = false;
    }
    lock.lock();
  }
  lock.unlock();
  if (!failed()) {
    ensure_open();  // a recording with nothing in it is still a session file
    close_part();
  }
  const uint64_t n = frames_written_;
  logger("io")->info("recording: {} frames written ({} dropped); the step loop spent {:.3g} ms per frame handing "
                     "them over, the writer thread {:.3g} ms per frame writing, flushing and adding to the XDMF "
                     "sidecar",
                     n, frames_dropped_.load(), n > 0 ? 1e3 * loop_seconds_.load() / n : 0.0,
                     n > 0 ? 1e3 * write_seconds_ / n : 0.0);
  if (rows_dropped_ > 0 || frames_dropped_ > 0)
    logger("io")->warn("recording dropped {} frames/snapshots and {} rows at the handoff (the writer was behind)",
                       frames_dropped_.load(), rows_dropped_.load());
}

}  // namespace granflow
