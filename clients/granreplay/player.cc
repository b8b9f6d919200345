#include "granreplay/player.hh"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <fmt/format.h>

#include "daemon/daemon_options.hh"
#include "granreplay/replay_samples.hh"
#include "model/errors.hh"

namespace granflow::granreplay {

namespace fdds = eprosima::fastdds::dds;

namespace {

/// Longest sleep between looks at the stop flag and the keys.
constexpr auto kMaxWait = std::chrono::milliseconds(50);
/// Made-up Status (a recording without /status) every this many wall seconds, as granflowd's default status_hz.
constexpr auto kMadeUpStatusPeriod = std::chrono::seconds(1);
/// Longest wait at exit for readers to acknowledge the last samples.
constexpr double kFlushSeconds = 2.0;
/// Longest wait before a frame for the readers to acknowledge the one before:
/// the fields topic keeps the last frame only, so a frame written while the
/// previous one is still unsent (a loaded machine delays Fast DDS's sender
/// thread) would replace it, and a replay is meant to show every frame.
const eprosima::fastrtps::Duration_t kFrameAckWait(0, 100'000'000);

PlaylistOptions playlist_options(const PlayOptions& o, double seconds_per_tau) {
  PlaylistOptions p;
  p.start_offset = o.start_offset;
  p.end = o.end;
  p.seconds_per_tau = seconds_per_tau;
  return p;
}

double bead_diameter_of(const Recording& r, const PlayOptions& o) {
  if (o.bead_diameter) return *o.bead_diameter;
  if (r.bead_diameter() && std::isfinite(*r.bead_diameter()) && *r.bead_diameter() > 0) return *r.bead_diameter();
  return 1e-3;
}

std::string kind_text(granflow::ReplayCommandKind kind) {
  switch (kind) {
    case granflow::REPLAY_PAUSE: return "pause";
    case granflow::REPLAY_RESUME: return "resume";
    case granflow::REPLAY_STEP: return "step";
    case granflow::REPLAY_SEEK: return "seek";
  }
  return fmt::format("unknown({})", static_cast<int>(kind));
}

}  // namespace

Player::Player(const Recording& recording, const PlayOptions& options, const dds::TransportConfig& transport)
    : recording_(recording),
      options_(options),
      unit_(!options.unit.empty() ? options.unit : !recording.unit().empty() ? recording.unit() : "silo"),
      file_name_(std::filesystem::path(recording.path()).filename().string()),
      seconds_per_tau_(seconds_per_tau(bead_diameter_of(recording, options))),
      playlist_(recording, playlist_options(options, seconds_per_tau_)) {
  dds::validate_unit_name(unit_);
  participant_ = std::make_unique<dds::Participant>(options_.domain, "granreplay/" + unit_, transport);
  const ReplayTopics& t = options_.topic_set;
  if (t.fields) fields_writer_ = participant_->create_writer(unit_, dds::TopicKind::fields, &fields_readers_);
  if (t.status) status_writer_ = participant_->create_writer(unit_, dds::TopicKind::status);
  if (t.state) state_writer_ = participant_->create_writer(unit_, dds::TopicKind::state);
  ack_writer_ = participant_->create_writer(unit_, dds::TopicKind::replay_ack, &inbox_.ack_readers());
  command_reader_ = participant_->create_reader(unit_, dds::TopicKind::replay_command, &inbox_);
  keys_ = std::make_unique<TerminalKeys>(options_.keys);
  bar_ = !options_.quiet && isatty(STDERR_FILENO);
}

Player::~Player() {
  if (command_reader_) {
    command_reader_->set_listener(nullptr);
    participant_->delete_reader(command_reader_);
  }
  if (bar_open_) std::fputs("\n", stderr);
}

// ---------------------------------------------------------------- timing

void Player::anchor(double at) {
  anchor_wall_ = Clock::now();
  anchor_at_ = at;
}

Player::Clock::time_point Player::due(const ReplayEvent& event) const {
  return anchor_wall_ + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double>((event.at - anchor_at_) / options_.rate));
}

double Player::current_sim_time() const {
  return recording_.time()[last_frame_.value_or(playlist_.first_frame())];
}

// ---------------------------------------------------------------- publishing

void Player::prefetch() {
  const auto& events = playlist_.events();
  size_t p = position_;
  while (p < events.size() && events[p].kind != ReplayEvent::Kind::frame) ++p;
  if (p >= events.size() || !fields_writer_) return;
  if (next_frame_index_ == events[p].index) return;
  recording_.read_frame(events[p].index, next_frame_, unit_);
  next_frame_index_ = events[p].index;
}

void Player::publish_frame(size_t index) {
  last_frame_ = index;
  ++frames_published_;
  if (fields_writer_ && fields_readers_.readers() > 0) {
    if (next_frame_index_ != index) recording_.read_frame(index, next_frame_, unit_);
    next_frame_index_ = index;
    fields_writer_->wait_for_acknowledgments(kFrameAckWait);
    if (!fields_writer_->write(&next_frame_)) say(fmt::format("frame {} not written", index));
  }
  if (recording_.status().empty()) {
    // No recorded Status: one made from this frame, at most every kMadeUpStatusPeriod.
    if (Clock::now() >= next_made_up_status_) {
      publish_status_row(status_from_frame(recording_, playlist_, index, seconds_per_tau_));
      next_made_up_status_ = Clock::now() + kMadeUpStatusPeriod;
    } else {
      last_status_ = status_from_frame(recording_, playlist_, index, seconds_per_tau_);
    }
  }
  if (recording_.state().empty()) publish_made_up_state(index);
}

void Player::publish_status_row(const RecordedStatus& row) {
  last_status_ = row;
  if (!status_writer_) return;
  ReplayInfo info{unit_, file_name_, options_.rate, paused_ || at_end_,
                  std::chrono::duration<double>(Clock::now() - started_).count()};
  granflow::Status status = replay_status(row, info);
  if (!status_writer_->write(&status)) say("Status not written");
}

void Player::publish_current_status() {
  if (recording_.status().empty() || !last_status_)
    last_status_ = status_from_frame(recording_, playlist_, last_frame_.value_or(playlist_.first_frame()),
                                     seconds_per_tau_);
  publish_status_row(*last_status_);
  next_made_up_status_ = Clock::now() + kMadeUpStatusPeriod;
}

void Player::publish_made_up_state(size_t frame) {
  if (!state_writer_) return;
  const std::optional<RecordedState> row = state_from_scene(recording_, frame);
  if (!row) return;
  granflow::BoundaryState state = replay_state(*row, unit_);
  // Published when it changes only (a rising plate): the topic is transient-local.
  if (last_made_up_state_ && last_made_up_state_->plate_height == row->plate_height) return;
  last_made_up_state_ = row;
  if (!state_writer_->write(&state)) say("BoundaryState not written");
}

void Player::publish(const ReplayEvent& e) {
  last_at_ = e.at;
  switch (e.kind) {
    case ReplayEvent::Kind::frame: publish_frame(e.index); break;
    case ReplayEvent::Kind::status: publish_status_row(recording_.status()[e.index]); break;
    case ReplayEvent::Kind::state:
      if (state_writer_) {
        granflow::BoundaryState state = replay_state(recording_.state()[e.index], unit_);
        if (!state_writer_->write(&state)) say("BoundaryState not written");
      }
      break;
  }
}

// ---------------------------------------------------------------- control

std::string Player::pause() {
  paused_ = true;
  return "";
}

std::string Player::resume() {
  if (at_end_) return "at the end of the recording: seek (or step after a seek) to play again";
  if (paused_) {
    paused_ = false;
    anchor(last_at_);  // the next event follows the last one published by its recorded interval
  }
  return "";
}

std::string Player::step() {
  const auto& events = playlist_.events();
  size_t p = position_;
  while (p < events.size() && events[p].kind != ReplayEvent::Kind::frame) ++p;
  if (p >= events.size()) {
    if (!options_.loop) return fmt::format("at the last frame (t = {:.6g} tau): nothing to step to", current_sim_time());
    position_ = 0;
    ++loops_;
    for (const ReplayEvent& e : playlist_.prelude()) publish(e);
    p = 0;
    while (p < events.size() && events[p].kind != ReplayEvent::Kind::frame) ++p;
  }
  paused_ = true;
  for (; position_ <= p; ++position_) publish(events[position_]);
  at_end_ = false;
  return "";
}

std::string Player::seek(double sim_time) {
  if (!std::isfinite(sim_time)) return "seek time is not a finite number";
  const std::optional<size_t> frame = playlist_.frame_at_or_after(recording_, sim_time);
  if (!frame)
    return fmt::format("seek {:g} tau: after the last frame played (t = {:.6g} tau)", sim_time,
                       recording_.time()[playlist_.last_frame()]);
  const size_t p = *playlist_.position_of_frame(*frame);
  for (const ReplayEvent& e : playlist_.context_at(p))
    if (e.kind != ReplayEvent::Kind::frame) publish(e);
  publish(playlist_.events()[p]);
  position_ = p + 1;
  at_end_ = false;
  anchor(playlist_.events()[p].at);
  return "";
}

void Player::answer(const granflow::ReplayCommand& c, const std::string& reason) {
  granflow::ReplayAck ack;
  ack.unit(unit_);
  ack.source(c.source());
  ack.seq(c.seq());
  ack.accepted(reason.empty());
  ack.reason(reason);
  ack.sim_time_applied(current_sim_time());
  if (!ack_writer_->write(&ack)) say(fmt::format("ack of seq {} from '{}' not written", c.seq(), c.source()));
  say(reason.empty() ? fmt::format("{} from '{}' seq {}: done, at t = {:.6g} tau", kind_text(c.kind()), c.source(),
                                   c.seq(), current_sim_time())
                     : fmt::format("{} from '{}' seq {} rejected: {}", kind_text(c.kind()), c.source(), c.seq(),
                                   reason));
}

void Player::handle_commands() {
  for (const granflow::ReplayCommand& c : inbox_.take()) {
    std::string reason;
    if (c.unit() != unit_) {
      reason = fmt::format("unit '{}' is not this replay's unit '{}'", dds::printable(c.unit(), 64), unit_);
    } else if (std::string why = dds::source_rejection(c.source()); !why.empty()) {
      reason = why;
    } else if (c.seq() == 0 || c.seq() <= seqs_.last(c.source())) {
      reason = fmt::format("seq {} already seen from '{}' (last {})", c.seq(), c.source(), seqs_.last(c.source()));
    } else {
      seqs_.record(c.source(), c.seq());
      switch (c.kind()) {
        case granflow::REPLAY_PAUSE: reason = pause(); break;
        case granflow::REPLAY_RESUME: reason = resume(); break;
        case granflow::REPLAY_STEP: reason = step(); break;
        case granflow::REPLAY_SEEK: reason = seek(c.seek_time()); break;
        default: reason = fmt::format("unknown replay command kind {}", static_cast<int>(c.kind()));
      }
    }
    answer(c, reason);
    if (c.unit() == unit_) publish_current_status();
  }
}

void Player::handle_keys(bool& quit) {
  while (const std::optional<char> key = keys_->poll()) {
    std::string reason;
    if (*key == 'q' || *key == 'Q') {
      quit = true;
      return;
    } else if (*key == ' ') {
      reason = paused_ ? resume() : pause();
    } else if (*key == 's' || *key == 'S') {
      reason = step();
    } else {
      continue;
    }
    if (!reason.empty()) say(reason);
    publish_current_status();
    progress(true);
  }
}

// ---------------------------------------------------------------- output

void Player::say(const std::string& line) {
  if (bar_open_) std::fputs("\r\033[K", stderr);
  bar_open_ = false;
  std::fprintf(stderr, "granreplay: %s\n", line.c_str());
}

void Player::progress(bool force) {
  if (options_.quiet) return;
  const auto now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_progress_).count();
  if (!force && since < (bar_ ? 0.2 : 5.0)) return;
  last_progress_ = now;
  const size_t played = last_frame_ ? *last_frame_ - playlist_.first_frame() + 1 : 0;
  const std::string line = fmt::format("t = {:.3f} tau  frame {}/{}  rate {:g}{}{}", current_sim_time(), played,
                                       playlist_.frames(), options_.rate, loops_ ? fmt::format("  loop {}", loops_) : "",
                                       at_end_ ? "  [end]" : paused_ ? "  [paused]" : "");
  if (bar_) {
    std::fprintf(stderr, "\r\033[K%s%s", line.c_str(), keys_->active() ? "   (space pause/resume, s step, q quit)" : "");
    bar_open_ = true;
  } else {
    std::fprintf(stderr, "granreplay: %s\n", line.c_str());
  }
  std::fflush(stderr);
}

void Player::flush_writers() {
  const eprosima::fastrtps::Duration_t wait(kFlushSeconds);
  for (fdds::DataWriter* w : {fields_writer_, status_writer_, state_writer_, ack_writer_})
    if (w) w->wait_for_acknowledgments(wait);
}

// ---------------------------------------------------------------- the loop

int Player::run(const std::atomic<bool>& stop) {
  started_ = Clock::now();
  const double recorded_span = playlist_.span();
  say(fmt::format("pid {}: {} (layout v{}, {} frames of {}, t = {:.6g} .. {:.6g} tau, {:.3g} s recorded) as unit "
                  "'{}' on domain {} at rate {:g}: rt/granflow/{}/{{fields,status,state/boundary}}; control on "
                  "rt/granflow/{}/cmd/replay",
                  static_cast<long>(getpid()), recording_.path(), recording_.format_version(), playlist_.frames(), recording_.frames(),
                  recording_.time()[playlist_.first_frame()], recording_.time()[playlist_.last_frame()],
                  recorded_span, unit_, options_.domain, options_.rate, unit_, unit_));
  if (recording_.wall_time().size() < recording_.frames())
    say(fmt::format("no wall times in the file: frames timed by sim time at {:.4g} s per tau (--bead-diameter)",
                    seconds_per_tau_));

  // The state and status a viewer holds before the first frame.
  for (const ReplayEvent& e : playlist_.prelude()) publish(e);
  if (recording_.state().empty()) publish_made_up_state(playlist_.first_frame());
  if (recording_.status().empty() || playlist_.prelude().empty()) publish_current_status();

  if (options_.wait_for_reader && fields_writer_) {
    say(fmt::format("waiting for a reader of rt/granflow/{}/fields", unit_));
    while (!stop.load() && fields_readers_.readers() == 0) inbox_.wait_until(Clock::now() + kMaxWait);
  }
  paused_ = options_.start_paused;
  if (paused_) say("paused: resume with space or `granctl replay resume`");
  const auto& events = playlist_.events();
  const double loop_gap = playlist_.frames() > 1 ? recorded_span / (playlist_.frames() - 1) : 1.0;
  anchor(events.front().at);
  last_at_ = events.front().at;
  progress(true);

  bool quit = false;
  while (!stop.load() && !quit) {
    handle_commands();
    handle_keys(quit);
    if (quit) break;
    const auto now = Clock::now();
    auto wake = now + kMaxWait;
    if (!paused_ && !at_end_) {
      if (position_ < events.size()) {
        const auto when = due(events[position_]);
        if (now >= when) {
          publish(events[position_++]);
          progress(false);
          continue;
        }
        prefetch();
        wake = std::min(wake, when);
      } else if (options_.loop) {
        ++loops_;
        position_ = 0;
        for (const ReplayEvent& e : playlist_.prelude()) publish(e);
        anchor(events.front().at - loop_gap);
        continue;
      } else if (options_.hold) {
        at_end_ = true;
        say("at the end: holding (seek or step to play again; q or SIGINT to quit)");
        publish_current_status();
        progress(true);
      } else {
        break;
      }
    }
    if (recording_.status().empty()) {
      if (now >= next_made_up_status_) publish_current_status();
      wake = std::min(wake, next_made_up_status_);
    }
    progress(false);
    inbox_.wait_until(wake);
  }
  progress(true);
  flush_writers();
  say(fmt::format("{} after {} frames published in {:.3g} s{}", stop.load() ? "stopped by signal" : quit ? "quit" : "done",
                  frames_published_, std::chrono::duration<double>(Clock::now() - started_).count(),
                  loops_ ? fmt::format(" ({} loops)", loops_) : ""));
  return 0;
}

}  // namespace granflow::granreplay
